"""The RG-1 figures from Python: the touchdown of the reference gear (the paper's figs. 2 and 3),
the effect of the friction coefficient f1, the limit surface and the classic curves of the
contact spot, and the classical root locus.

    .venv/bin/python examples/rg1_figures.py [OUTDIR]      (default: out-python)

Needs pyshimmy (scripts/python.sh) and matplotlib (Debian: python3-matplotlib). Prints the
key figures and the files it wrote; docs/python.md walks through the calls it makes.
"""
import os
import sys
from concurrent.futures import ThreadPoolExecutor

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pyshimmy  # noqa: E402

MODE_COLOURS = {"x": "tab:blue", "y": "tab:green", "gamma": "tab:red", "tyre": "tab:orange"}
METHOD_STYLES = {"exact": ("k", "-", 2.4), "table": ("tab:cyan", "--", 1.2),
                 "pade": ("tab:blue", "-", 1.0), "ellipsoid": ("tab:orange", "-", 1.0)}


def save(fig, outdir, name, written):
    path = os.path.join(outdir, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)


def mark_spinup(ax, t_spin):
    ax.axvline(t_spin, color="k", ls="--", lw=0.8)


def touchdown_figure(res, outdir, written):
    """Fig. 2: x, y (mm), gamma (deg) and the slip w (m/s) against t, spin-up dashed."""
    t, t_spin = res.t, res.spinup_time
    panels = [(res.x * 1e3, "x, mm"), (res.y * 1e3, "y, mm"),
              (np.degrees(res.gamma), "gamma, deg"), (res.w, "slip w, m/s")]
    fig, axes = plt.subplots(4, 1, figsize=(9, 9.5), sharex=True)
    for ax, (values, label) in zip(axes, panels):
        ax.plot(t, values, lw=0.8)
        mark_spinup(ax, t_spin)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[3].annotate("spin-up %.4f s" % t_spin, (t_spin, 0.8 * res.w.max()),
                     xytext=(8, 0), textcoords="offset points")
    axes[-1].set_xlabel("t, s")
    fig.suptitle("RG-1 touchdown at %g m/s (%s law): displacements and slip (paper fig. 2)"
                 % (res.config["run.speed"], res.config["contact.method"]))
    fig.tight_layout()
    save(fig, outdir, "touchdown.png", written)


def dense_window(config, t0, t1, step=1e-6):
    """The grip spike resolved: a Simulation to t0, then samples every `step` up to t1."""
    sim = pyshimmy.Simulation(config)
    sim.advance(t0)
    rows = sim.advance(t1, sample_step=step)
    return rows, sim.spinup_time


def accelerations_figure(res, outdir, written):
    """Fig. 3: n_x, n_y in g, the summary's peaks marked; a zoom on the end of spin-up with
    the 0.5 ms samples and the same instants resolved at 1 us by a Simulation."""
    s, t, t_spin = res.summary, res.t, res.spinup_time
    fig = plt.figure(figsize=(10, 9))
    grid = fig.add_gridspec(3, 2, height_ratios=[1, 1, 1.1])
    ax_x, ax_y = fig.add_subplot(grid[0, :]), fig.add_subplot(grid[1, :])
    for ax, name in ((ax_x, "n_x"), (ax_y, "n_y")):
        ax.plot(t, res[name], lw=0.7)
        mark_spinup(ax, t_spin)
        ax.set_ylabel(name + ", g")
        ax.set_xlabel("t, s")
        ax.grid(alpha=0.3)
    ax_x.plot(s["t_max_nx"], res.n_x[0], "rv")
    ax_x.annotate("touchdown %.2f g" % res.n_x[0], (0, res.n_x[0]), xytext=(10, 0),
                  textcoords="offset points", va="center")
    ax_x.axhline(s["max_abs_nx_after_spinup_g"], color="r", ls=":", lw=0.8)
    ax_x.annotate("after spin-up %.2f g" % s["max_abs_nx_after_spinup_g"],
                  (1.2, s["max_abs_nx_after_spinup_g"]), xytext=(0, 4), textcoords="offset points")
    ny_peak = np.sign(res.n_y[np.argmin(np.abs(t - s["t_max_ny"]))]) * s["max_abs_ny_g"]
    ax_y.plot(s["t_max_ny"], ny_peak, "rv")
    ax_y.annotate("grip %.2f g at %.4f s" % (s["max_abs_ny_g"], s["t_max_ny"]),
                  (s["t_max_ny"], ny_peak), xytext=(10, -4), textcoords="offset points")
    rows, _ = dense_window(res.config, 0.70, 0.715)
    window = (t >= 0.70) & (t <= 0.715)
    summary_peak = {"n_x": s["max_abs_nx_after_spinup_g"], "n_y": s["max_abs_ny_g"]}
    for j, name in enumerate(("n_x", "n_y")):
        ax = fig.add_subplot(grid[2, j])
        ax.plot(rows[:, 0], rows[:, pyshimmy.COLUMNS.index(name)], lw=1,
                label="Simulation, samples every 1 us")
        ax.plot(t[window], res[name][window], "o", ms=4, label="simulate, every 0.5 ms")
        ax.axhline(summary_peak[name], color="r", ls=":", lw=0.9,
                   label="summary peak (parabola through 3 samples)")
        mark_spinup(ax, t_spin)
        ax.set_xlabel("t, s")
        ax.set_ylabel(name + ", g")
        ax.set_title("end of spin-up, zoomed", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7.5, loc="center left")
    fig.suptitle("RG-1: accelerations of the wheel centre (paper fig. 3)")
    fig.tight_layout()
    save(fig, outdir, "accelerations.png", written)
    return rows


def resolved_maxima(config, f1, step=1e-5):
    """max |n_y| and max |n_x| after spin-up of a whole touchdown sampled every `step`: the
    short spikes at the end of spin-up fall between the 0.5 ms samples of the summary."""
    sim = pyshimmy.Simulation(config, f1=f1)
    rows = sim.advance(config["run.t_end"], sample_step=step)
    after = rows[:, 0] > sim.spinup_time
    n_x, n_y = (rows[:, pyshimmy.COLUMNS.index(c)] for c in ("n_x", "n_y"))
    return np.abs(n_y).max(), np.abs(n_x[after]).max() if after.any() else np.nan


def f1_figure(config, outdir, written):
    """Spin-up time, peaks and max |y| against f1 (a sweep, and the peaks resolved at 10 us
    by Simulations on two threads), and n_y(t) for three values."""
    values = np.round(np.linspace(0.3, 0.9, 13), 3)
    sw = pyshimmy.sweep(config, {"contact.f1": list(values)}, progress=False)
    f1 = sw["contact.f1"]
    with ThreadPoolExecutor(2) as pool:  # the library releases the GIL
        resolved = np.array(list(pool.map(lambda v: resolved_maxima(config, v), f1)))
    # the rigid gear spins up in J_y0 V / (R (f1 N R + M_y)), M_y the rolling-friction torque
    spot = pyshimmy.Spot.from_config(config)
    M_y = float(spot.resultants(0.0, 0.0, 0.0).My)
    J, R, V = config["gear.J_y0"], config["gear.radius"], config["run.speed"]
    fine = np.linspace(f1[0], f1[-1], 200)
    fig = plt.figure(figsize=(13, 8))
    grid = fig.add_gridspec(2, 3)
    ax = fig.add_subplot(grid[0, 0])
    ax.plot(f1, sw["spinup_time"], "o-", label="simulated")
    ax.plot(fine, J * V / (R * (fine * spot.N * R + M_y)), "k--", lw=0.8,
            label="rigid gear J_y0 V / (R (f1 N R + M_y))")
    ax.set_ylabel("spin-up time, s")
    ax.legend(fontsize=8)
    panels = [ax]
    ax = fig.add_subplot(grid[0, 1])
    ax.plot(f1, sw["max_abs_ny_g"], "o-", label="summary (0.5 ms samples)")
    ax.plot(f1, resolved[:, 0], "s--", mfc="none", label="samples every 10 us")
    ax.set_ylabel("max |n_y|, g")
    ax.legend(fontsize=8)
    panels.append(ax)
    ax = fig.add_subplot(grid[0, 2])
    ax.plot(f1, sw["max_abs_nx_g"], "^-", label="max |n_x| (the touchdown step)")
    ax.plot(f1, sw["max_abs_nx_after_spinup_g"], "o-", label="after spin-up, summary")
    ax.plot(f1, resolved[:, 1], "s--", mfc="none", label="after spin-up, every 10 us")
    ax.set_ylabel("max |n_x|, g")
    ax.legend(fontsize=8)
    panels.append(ax)
    ax = fig.add_subplot(grid[1, 0])
    ax.plot(f1, sw["max_abs_y"] * 1e3, "o-")
    ax.set_ylabel("max |y|, mm")
    panels.append(ax)
    for ax in panels:
        ax.set_xlabel("f1 (f2 = %g)" % config["contact.f2"])
        ax.grid(alpha=0.3)
    ax = fig.add_subplot(grid[1, 1:])
    for value in (0.4, 0.6, 0.8):
        r = pyshimmy.simulate(config, f1=value)
        line, = ax.plot(r.t, r.n_y, lw=0.7, label="f1 = %g" % value)
        ax.axvline(r.spinup_time, color=line.get_color(), ls="--", lw=0.8)
    ax.set_xlabel("t, s")
    ax.set_ylabel("n_y, g")
    ax.set_title("n_y(t), spin-up dashed", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.suptitle("RG-1: effect of the sliding friction coefficient f1 (%d touchdowns, one sweep)"
                 % len(sw))
    fig.tight_layout()
    save(fig, outdir, "f1_effect.png", written)
    return sw, resolved


def unregularised(spot):
    """The same spot without regularisation: the dry law itself."""
    return spot.replace(delta=0.0)


def sections(spot, method):
    """Meridians of the limit surface: sliding along (v2 = 0) and across (v1 = 0) the
    heading, the direction (v, a omega) going once round; (name, force, torque) in units of
    f1 N or f2 N and f N a."""
    a, N, f = spot.a, spot.N, 0.5 * (spot.f1 + spot.f2)
    theta = np.linspace(0.0, 2 * np.pi, 1441)
    out = []
    for name, v1, v2 in (("along the heading", np.sin(theta), 0.0),
                         ("across the heading", 0.0, np.sin(theta))):
        r = spot.resultants(v1, v2, np.cos(theta) / a, method=method)
        force = -r.F1 / (spot.f1 * N) if name.startswith("along") else -r.F2 / (spot.f2 * N)
        out.append((name, r, force, -r.Mz / (f * N * a)))
    return out


def limit_surface_figure(spot, outdir, written):
    """The limit surface (F1/(f1 N), F2/(f2 N), Mz/(f N a)) over all sliding directions, and
    its sections for sliding along and across the heading, against the ellipsoidal law."""
    a, N, f = spot.a, spot.N, 0.5 * (spot.f1 + spot.f2)
    ls = spot.limit_surface(n=49, method="exact")
    X, Y, Z = -ls.F1 / (spot.f1 * N), -ls.F2 / (spot.f2 * N), -ls.Mz / (f * N * a)
    spin_share = ls.omega * a  # cos of the polar angle: a omega / |(v1, v2, a omega)|
    colours = {"along the heading": "tab:blue", "across the heading": "tab:red"}
    fig = plt.figure(figsize=(13.5, 5.6))
    grid = fig.add_gridspec(1, 2, width_ratios=[1.15, 1])
    ax = fig.add_subplot(grid[0, 0], projection="3d", computed_zorder=False)
    ax.plot_surface(X, Y, Z, facecolors=plt.cm.coolwarm((spin_share + 1) / 2), rstride=1,
                    cstride=1, linewidth=0.1, edgecolor=(0, 0, 0, 0.12), shade=False,
                    alpha=0.7, zorder=1)
    for name, r, _, _ in sections(spot, "exact"):  # drawn over the surface, back half too
        ax.plot(-r.F1 / (spot.f1 * N), -r.F2 / (spot.f2 * N), -r.Mz / (f * N * a),
                color=colours[name], lw=1.6, zorder=2)
    ax.set_box_aspect((1, 1, 0.6))
    ax.set_xticks([-1, -0.5, 0, 0.5, 1])
    ax.set_yticks([-1, -0.5, 0, 0.5, 1])
    ax.set_zticks([-0.5, 0, 0.5])
    ax.set_xlabel("-F1 / (f1 N)")
    ax.set_ylabel("-F2 / (f2 N)")
    ax.set_zlabel("-Mz / (f N a)")
    ax.view_init(elev=20, azim=-60)
    mappable = plt.cm.ScalarMappable(cmap="coolwarm", norm=plt.Normalize(-1, 1))
    fig.colorbar(mappable, ax=ax, shrink=0.55, pad=0.1,
                 label="a omega / |(v1, v2, a omega)|\n(+-1: pure spin, 0: pure sliding)")
    ax.set_title("limit surface, exact law (sections drawn)", fontsize=10)
    ax = fig.add_subplot(grid[0, 1])
    for method, style in (("exact", "-"), ("ellipsoid", ":")):
        for name, _, force, torque in sections(spot, method):
            ax.plot(force, torque, style, color=colours[name], lw=1.4,
                    label="%s, sliding %s" % (method, name))
    spin = -float(spot.resultants(0.0, 0.0, 1.0, method="exact").Mz) / (f * N * a)
    ax.plot([-1, -1, 1, 1, -1], [-spin, spin, spin, -spin, -spin], "k--", lw=0.8,
            label="force and torque clamped independently")
    ax.set_xlabel("-F1 / (f1 N) along, -F2 / (f2 N) across the heading")
    ax.set_ylabel("-Mz / (f N a),  f = (f1 + f2)/2")
    ax.set_title("sections: the combined law couples slip and spin", fontsize=10)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    fig.suptitle("RG-1 contact spot: a = %g m, b = %g m, %s pressure, f1 = %g, f2 = %g, "
                 "h a = %g, N = %g N, no regularisation"
                 % (a, spot.b, spot.pressure, spot.f1, spot.f2, spot.h * a, N))
    fig.tight_layout()
    save(fig, outdir, "limit_surface.png", written)


def curves_figure(spot, outdir, written):
    """F1/(f1 N) and Mz/(f N a) against a omega/u for every method (curves.csv's quantities),
    and each fast method's error against the exact law."""
    a, N, f = spot.a, spot.N, 0.5 * (spot.f1 + spot.f2)
    k = np.logspace(-2, 2, 241)
    curves = {}
    for method in pyshimmy.METHODS:
        r = spot.resultants(1.0, 0.0, k / a, method=method)  # u = 1 m/s along the heading
        curves[method] = (-r.F1 / (spot.f1 * N), -r.Mz / (f * N * a))
    fig, axes = plt.subplots(3, 1, figsize=(9, 10), sharex=True)
    for method, (F, M) in curves.items():
        colour, ls, lw = METHOD_STYLES[method]
        axes[0].plot(k, F, color=colour, ls=ls, lw=lw, label=method)
        axes[1].plot(k, M, color=colour, ls=ls, lw=lw, label=method)
        if method != "exact":
            F0, M0 = curves["exact"]
            err = np.maximum(np.abs(F - F0), np.abs(M - M0))
            axes[2].plot(k, err, color=colour, ls=ls, lw=lw, label=method)
    axes[0].set_ylabel("-F1 / (f1 N)")
    axes[1].set_ylabel("-Mz / (f N a),  f = (f1 + f2)/2")
    axes[2].set_ylabel("error against exact\n(F1 and Mz above, larger)")
    axes[2].set_yscale("log")
    axes[2].set_xlabel("a omega / u   (sliding along the heading, u = 1 m/s)")
    for ax in axes:
        ax.set_xscale("log")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle("RG-1 spot: the classic F and Mz curves of every friction method")
    fig.tight_layout()
    save(fig, outdir, "contact_curves.png", written)


def root_locus_figure(config, outdir, written):
    """The classical analysis: roots in the complex plane coloured by speed, and real part and
    frequency against speed coloured by mode."""
    st = pyshimmy.stability(config)
    V = np.repeat(st.speeds[:, None], st.re.shape[1], axis=1)
    upper = st.im >= 0  # a conjugate pair once
    oscillating = st.im > 0
    fig = plt.figure(figsize=(12, 8.5))
    grid = fig.add_gridspec(2, 2, width_ratios=[1.05, 1])
    ax = fig.add_subplot(grid[:, 0])
    points = ax.scatter(st.re[upper], st.im[upper] / (2 * np.pi), c=V[upper], s=3,
                        cmap="viridis")
    fig.colorbar(points, ax=ax, label="speed V, m/s")
    ax.axvline(0.0, color="k", lw=0.8)
    low = st.re[oscillating].min()
    ax.set_xlim(1.1 * low, max(2.0, 0.1 * -low))
    ax.set_xlabel("real part, 1/s  (> 0: unstable)")
    ax.set_ylabel("imaginary part / 2 pi, Hz")
    ax.set_title("root locus (the real tyre root lies further left)", fontsize=10)
    ax.grid(alpha=0.3)
    ax_re, ax_f = fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[1, 1])
    for index, mode in enumerate(pyshimmy.MODES):
        sel = upper & (st.mode == index)
        ax_re.plot(V[sel], st.re[sel], ".", ms=2, color=MODE_COLOURS[mode])
        sel = oscillating & (st.mode == index)
        ax_f.plot(V[sel], st.frequency_hz[sel], ".", ms=2, color=MODE_COLOURS[mode],
                  label=mode)
    ax_re.axhline(0.0, color="k", lw=0.8)
    ax_re.set_ylim(1.1 * low, max(2.0, 0.1 * -low))
    ax_re.set_ylabel("real part, 1/s")
    ax_f.set_ylabel("frequency, Hz")
    for c in st.critical:
        for ax in (ax_re, ax_f):
            ax.axvline(c["speed"], color="k", ls="--", lw=0.8)
    for ax in (ax_re, ax_f):
        ax.set_xlabel("speed V, m/s")
        ax.grid(alpha=0.3)
    ax_f.legend(fontsize=8, markerscale=5, title="mode (both panels)", title_fontsize=8,
                loc="center right")
    verdict = ("stable over %g-%g m/s, largest real part %.3g 1/s at %.3g m/s"
               % (st.speeds[0], st.speeds[-1], st.max_real_part, st.speed_of_max)
               if st.stable else "unstable: %d critical speeds" % len(st.critical))
    fig.suptitle("RG-1, classical shimmy theory (%s tyre): %s"
                 % (config["tyre.model"], verdict))
    fig.tight_layout()
    save(fig, outdir, "root_locus.png", written)
    return st


def main(argv):
    if len(argv) > 2 or (len(argv) == 2 and argv[1].startswith("-")):
        print("usage: rg1_figures.py [OUTDIR]   (default out-python)", file=sys.stderr)
        return 2
    outdir = argv[1] if len(argv) == 2 else "out-python"
    os.makedirs(outdir, exist_ok=True)
    written = []
    config = pyshimmy.Config()  # RG-1, examples/rg1.ini
    res = pyshimmy.simulate(config)
    s = res.summary
    J, R, V = config["gear.J_y0"], config["gear.radius"], config["run.speed"]
    spot = pyshimmy.Spot.from_config(config)
    M_y = float(spot.resultants(0.0, 0.0, 0.0).My)
    print("RG-1 touchdown at %g m/s, %g N, %s law, %g s (pyshimmy %s)"
          % (V, spot.N, config["contact.method"], config["run.t_end"], pyshimmy.__version__))
    print("  spin-up time              %.6f s  (rigid gear %.6f s)"
          % (res.spinup_time, J * V / (R * (spot.f1 * spot.N * R + M_y))))
    print("  n_x at touchdown          %.4f g" % res.n_x[0])
    print("  max |n_x| after spin-up   %.4f g" % s["max_abs_nx_after_spinup_g"])
    print("  max |n_y|                 %.4f g at %.5f s" % (s["max_abs_ny_g"], s["t_max_ny"]))
    print("  max |y|, max |gamma|      %.4f mm, %.4f deg"
          % (s["max_abs_y"] * 1e3, np.degrees(s["max_abs_gamma"])))
    print("  energy error              %.2g   (%d steps)" % (s["energy_error"], s["steps"]))
    touchdown_figure(res, outdir, written)
    rows = accelerations_figure(res, outdir, written)
    t = rows[:, 0]
    n_x, n_y = (rows[:, pyshimmy.COLUMNS.index(c)] for c in ("n_x", "n_y"))
    after = t > res.spinup_time
    i, j = np.argmax(np.abs(n_y)), np.argmax(np.abs(n_x[after]))
    print("  resolved at 1 us (Simulation, 0.70-0.715 s): max |n_y| %.4f g at %.6f s, "
          "max |n_x| after spin-up %.4f g" % (abs(n_y[i]), t[i], abs(n_x[after][j])))
    sw, resolved = f1_figure(config, outdir, written)
    print("effect of f1 (f2 = %g; peaks: summary / sampled every 10 us):" % config["contact.f2"])
    print("  f1     spin-up s   max|n_y| g       max|n_x| after g   max|y| mm")
    for k in range(len(sw)):
        print("  %-5g  %9.4f   %6.3f / %6.3f  %6.3f / %6.3f   %9.3f"
              % (sw["contact.f1"][k], sw["spinup_time"][k], sw["max_abs_ny_g"][k],
                 resolved[k, 0], sw["max_abs_nx_after_spinup_g"][k], resolved[k, 1],
                 sw["max_abs_y"][k] * 1e3))
    dry = unregularised(spot)
    limit_surface_figure(dry, outdir, written)
    curves_figure(dry, outdir, written)
    spin = dry.resultants(0.0, 0.0, 1.0, method="exact")
    print("spot: pure-spin torque %.1f N m (%.4f f N a, f = (f1+f2)/2)"
          % (-float(spin.Mz), -float(spin.Mz) / (0.5 * (dry.f1 + dry.f2) * dry.N * dry.a)))
    st = root_locus_figure(config, outdir, written)
    print("classical stability: %s over %g-%g m/s, largest real part %.4g 1/s at %.4g m/s"
          % ("stable" if st.stable else "unstable", st.speeds[0], st.speeds[-1],
             st.max_real_part, st.speed_of_max))
    print("wrote:")
    for path in written:
        print("  " + path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
