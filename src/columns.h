/* Internal: the time-series columns' units and meanings (docs/outputs.md), for the FMU's
 * variables; their names are shimmy_column_name's. */
#ifndef SHIMMY_COLUMNS_H
#define SHIMMY_COLUMNS_H

/* Unit of a column in the registry's notation ("" for none), NULL out of range. */
const char *column_unit(int column);

/* One line on what a column is, NULL out of range. */
const char *column_description(int column);

#endif
