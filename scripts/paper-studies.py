#!/usr/bin/python3
"""Write the paper-size study files of issue 26 (inputs/studies/*-paper.toml and
four-particles-medium.toml): their case lists are long geometric grids, generated here so that
every coordinate can be audited. Run from the repository root:

    /usr/bin/python3 scripts/paper-studies.py MEASURED_RATE

MEASURED_RATE: CG particle-steps per CPU-second of `delam coarse run --integrator fast
--threads 1` (docs/validation/paper-claims.md says how it was measured). Every file's comment
carries its claim, the metric that decides it and its cost per case derived from
particles x steps / rate. Overwrites only the files it names.
"""
import math
import sys

RATE = float(sys.argv[1])
A = 5.0  # CG lattice constant, A


def particles(lx_nm, ly_nm):
    nx = round(lx_nm * 10 / A)
    ny = round(ly_nm * 10 / (A * math.sqrt(3) / 2))
    return nx * ny


def cost(lx, ly, steps):
    """core-hours of one case at c = 1, and at c = 2, 4 (cost ~ c^-3)."""
    h = particles(lx, ly) * steps / RATE / 3600
    return h, h / 8, h / 64


def cost_lines(lx, ly, steps_typ=1_000_000, steps_cap=2_000_000):
    n = particles(lx, ly)
    t, t2, t4 = cost(lx, ly, steps_typ)
    u = cost(lx, ly, steps_cap)[0]
    return [
        f"Cost per case: {n:,} CG particles (a = 5 A) x ~{steps_typ:,} steps to the criterion",
        f"(up to the {steps_cap:,}-step cap) / {RATE:.3g} particle-steps per CPU-second = ~{t:.0f}",
        f"core-hours ({u:.0f} at the cap); at [coarse] coarsening c = 2 ~{t2:.1f}, c = 4 ~{t4:.2f}",
        "(cost ~ c^-3: c^-2 particles, c^-1 steps). Rate measured 2026-12-25 with a niced",
        "40,000-step `delam coarse run --integrator fast --threads 1` of 27,800 particles on a",
        "2-core AMD EPYC loaded by five other jobs (load average ~12): CPU time, not wall",
        "(docs/validation/paper-claims.md). The steps are an estimate: the first case measures them.",
    ]


def comment(lines):
    return "".join(f"# {l}\n" if l else "#\n" for l in lines)


def fmt(x):
    return f"{x:.2f}".rstrip("0").rstrip(".")


# ---- Fig. 5: four particles ------------------------------------------------------------------
ASPECT = 1.05  # rectangle s x 1.05 s: close to square, not square (the paper avoided symmetry)
OFFSET = (2.7, -1.9)  # nm: centre close to, not at, the sheet centre (and off the lattice's axes)


def rectangle(s):
    hx, hy = s / 2, ASPECT * s / 2
    cx, cy = OFFSET
    pts = [(cx - hx, cy - hy), (cx + hx, cy - hy), (cx - hx, cy + hy), (cx + hx, cy + hy)]
    return "[" + ", ".join(
        f"{{ center_nm = [{fmt(x)}, {fmt(y)}], diameter_nm = 8 }}" for x, y in pts) + "]"


def particle_axis(spacings):
    labels = ", ".join(f'"s{s:03d}"' for s in spacings)
    values = ",\n".join("  " + rectangle(s) for s in spacings)
    return f"[group.axes.particles]\nlabels = [{labels}]\nvalues = [\n{values},\n]\n"


def four_group(name, title, size, layers, spacings, mass=None, coarsening=None):
    extra = f"mass = {mass}\n" if mass else ""
    extra += f"coarsening = {coarsening}\n" if coarsening else ""
    return (f"\n[[group]]\nname = \"{name}\"\nmodels = [\"coarse\"]\ncombine = \"cross\"\n"
            f"[group.scenario]\nschema = 1\nname = \"{title}\"\n[group.scenario.sheet]\n"
            f"size_nm = [{size}, {size}]\nboundary = \"open\"\n[[group.scenario.particles]]\n"
            f"center_nm = [0.0, 0.0]\ndiameter_nm = 8\n[group.scenario.coarse]\n{extra}"
            f"edge_band_nm = 5\n[group.axes]\nsheet.layers = {layers}\n" + particle_axis(spacings))


def four_particles_paper():
    s_main = list(range(40, 241, 10))
    s_n10 = list(range(60, 301, 10))
    head = comment([
        "The four-particle delamination transition (paper Fig. 5, LaTeX numbering; issue 26 claim 1):",
        "600 x 600 nm open sheet, four 8 nm particles on a rectangle s x 1.05 s (the minimum spacing",
        f"is s) centred at ({OFFSET[0]}, {OFFSET[1]}) nm: close to square and to the centre but",
        "neither exactly, as the paper chose, to avoid symmetry artefacts. n = 1, 2, 5 (group n) over",
        "s = 40-240 nm and n = 10 (group n10, coarse.mass = 2.7 g/mol: the smallest stable mass,",
        "docs/model.md \"Particle mass\") over s = 60-300 nm, every 10 nm, so that s*(n) is bracketed",
        "to 10 nm for n = 1, 2, 5, 10 even if s* ~ n^(1/4) (s*(10) / s*(1) = 1.78).",
        "Claim: a sharp transition of the centre height at s*(n), delaminated at s = 60 nm and",
        "conformed at 160 nm for n = 1; s / n^(1/4) collapses n = 1 and 2 and fails for n = 5.",
        "Deciding metric: center_height_A of `delam measure` (the height at the centre of the",
        "particle group) against s per n; conformed: below 2 A (the paper's wrinkle-interior",
        "height threshold, Figs. 3-4); s*(n) = the midpoint of the last delaminated and the first",
        "conformed spacing.",
        "Deciding subset: n1-s060 and n1-s160 (delaminated / conformed), then per n a bisection",
        "of ~5 cases inside its range (about 22 cases for the four s*(n)); the rest maps the curve.",
        *cost_lines(600, 600),
        f"{len(s_main) * 3 + len(s_n10)} cases: CLUSTER-SIZED, use `delam study emit-slurm` (docs/validation/paper-claims.md).",
    ])
    body = ("schema = 1\nname = \"four-particles-paper\"\n"
            "description = \"Fig. 5: 600 x 600 nm, four 8 nm particles on an off-centre s x 1.05 s "
            "rectangle, n = 1, 2, 5, 10\"\nsize = \"paper\"\ncluster_sized = true\n\n"
            "[run]\ncoarse_integrator = \"fast\"\n")
    body += four_group("n", "four-particles-paper", 600, "[1, 2, 5]", s_main)
    body += four_group("n10", "four-particles-paper", 600, "[10]", s_n10, mass=2.7)
    return head + body


def four_particles_medium():
    s = [20, 30, 40, 50, 60, 80, 100]
    head = comment([
        "The four-particle sweep (paper Fig. 5, LaTeX numbering) at medium size: 150 x 150 nm open",
        "sheet, four 8 nm particles on a rectangle s x 1.05 s centred at "
        f"({OFFSET[0]}, {OFFSET[1]}) nm (close to",
        "square and to the centre, neither exactly, as the paper chose); n = 1, 2, 5 and 10",
        "(n = 10 at coarse.mass = 2.7 g/mol, docs/model.md \"Particle mass\"). The 150 nm sheet",
        "cuts the stress field off within ~25 nm of the particles at s = 100 nm, so this rung",
        "shows the trend, not the paper's s*(n): that is four-particles-paper.toml.",
        "Metric: center_height_A against s per n and against s / n^(1/4).",
        *cost_lines(150, 150, 300_000, 2_000_000),
    ])
    body = ("schema = 1\nname = \"four-particles-medium\"\n"
            "description = \"150 x 150 nm, four 8 nm particles on an off-centre s x 1.05 s "
            "rectangle, n = 1, 2, 5, 10\"\nsize = \"medium\"\ncluster_sized = false\n\n"
            "[run]\ncoarse_integrator = \"fast\"\n")
    body += four_group("n", "four-particles-medium", 150, "[1, 2, 5]", s)
    body += four_group("n10", "four-particles-medium", 150, "[10]", s, mass=2.7)
    return head + body


HERE_C = 4  # the coarsening the ladder validates for the centre height (docs/validation/resolution-ladder.md)


def here_study_head(name, description):
    """The top of a claim-1 study file that runs here: name, description, size and integrator."""
    return (f"schema = 1\nname = \"{name}\"\ndescription = \"{description}\"\n"
            "size = \"paper\"\ncluster_sized = false\n\n[run]\ncoarse_integrator = \"fast\"\n")


def four_particles_here():
    """The deciding first wave of four-particles-paper.toml at coarsening HERE_C (fits 2 cores)."""
    waves = [("n1", "[1]", [60, 100, 160], None), ("n2", "[2]", [60, 120, 160], None),
             ("n5", "[5]", [80, 160, 240], None), ("n10", "[10]", [100, 180, 260], 2.7)]
    c = HERE_C
    n = particles(600 / c, 600 / c)
    head = comment([
        "Claim 1 (paper Fig. 5, LaTeX numbering) as it runs here: the first wave of the deciding",
        "subset of four-particles-paper.toml (the same 600 x 600 nm sheet, particles and",
        f"criterion) at [coarse] coarsening = {c} (a' = {5 * c} A, {n:,} CG particles per case),",
        "the coarsest c the resolution ladder validates for the centre height",
        "(docs/validation/resolution-ladder.md: within the comparison's 3 A of c = 1 on the drape,",
        "0.2 A, and the nucleus, 2.7 A). 2 lattice spacings per 8 nm particle radius: the profiles near the",
        "particles are NOT validated at this c (they are at c = 1 only), so this file decides the",
        "centre height verdict (delaminated / conformed) and nothing that needs the profiles.",
        "Cases: n = 1 at s = 60, 100, 160 nm; n = 2 at 60, 120, 160; n = 5 at 80, 160, 240;",
        "n = 10 (coarse.mass = 2.7 g/mol, as in the paper file) at 100, 180, 260. Run in that",
        "order (`--case n1-...` first); each case resumes from its checkpoint.",
        f"Cost per case: ~{n:,} particles x the measured steps (results page:",
        "docs/validation/paper-claims.md).",
    ])
    body = here_study_head("four-particles-here", f"Fig. 5 first wave at coarsening {c}: 600 x 600 nm, "
                           "four 8 nm particles, n = 1, 2, 5, 10")
    for name, layers, spacings, mass in waves:
        body += four_group(name, "four-particles-here", 600, layers, spacings, mass=mass, coarsening=c)
    return head + body


def four_particles_bisect_here():
    """The first bisection step of s*(1) after the first wave, at coarsening HERE_C."""
    c = HERE_C
    n = particles(600 / c, 600 / c)
    head = comment([
        "Claim 1 (paper Fig. 5, LaTeX numbering): the first bisection step of s*(1), the n = 1",
        "transition spacing, after the first wave of four-particles-here.toml (same sheet, particles,",
        f"criterion and coarsening {c}, {n:,} CG particles per case). The first wave brackets s*(1)",
        "between 60 nm (delaminated) and 160 nm (conformed); s = 100 nm decides the half:",
        "run s080 if s = 100 nm conformed, s130 if it delaminated (`--case n1-layers1-s080` or",
        "`--case n1-layers1-s130`); the other case is listed for the record and not needed.",
        "Cost per case: as four-particles-here.toml (docs/validation/paper-claims.md).",
    ])
    body = here_study_head("four-particles-bisect-here",
                           f"Fig. 5, n = 1: the first bisection of s*(1) at coarsening {c}")
    body += four_group("n1", "four-particles-bisect-here", 600, "[1]", [80, 130], coarsening=c)
    return head + body


def four_particles_bisect2_here():
    """The second bisection step of s*(1) and the first test of the n = 2 collapse, at HERE_C."""
    c = HERE_C
    n = particles(600 / c, 600 / c)
    head = comment([
        "Claim 1 (paper Fig. 5, LaTeX numbering): the second bisection step of s*(1) and the first",
        "test of the s / n^(1/4) collapse for n = 2, after four-particles-here.toml and",
        f"four-particles-bisect-here.toml (same sheet, particles, criterion and coarsening {c},",
        f"{n:,} CG particles per case). At the criterion, n = 1 was delaminated at s = 80 nm (centre",
        "19.9 A) and conformed at 100 nm, so s*(1) lies in (80, 100) nm: s = 90 nm halves that.",
        "The collapse s*(2) = 2^(1/4) s*(1) = 1.19 s*(1) then puts s*(2) in (95, 119) nm, so n = 2",
        "must be delaminated at s = 95 nm (1.19 x 80) if the collapse holds; conformed there refutes",
        "it (s*(2) / s*(1) < 95 / 80). Cost per case: as four-particles-here.toml",
        "(docs/validation/paper-claims.md).",
    ])
    body = here_study_head("four-particles-bisect2-here",
                           f"Fig. 5: s*(1) between 80 and 100 nm halved, n = 2 at 1.19 x 80 nm, coarsening {c}")
    body += four_group("n1", "four-particles-bisect2-here", 600, "[1]", [90], coarsening=c)
    body += four_group("n2", "four-particles-bisect2-here", 600, "[2]", [95], coarsening=c)
    return head + body


# ---- Fig. 2 / Figs. 3-4: nuclei -------------------------------------------------------------
NUCLEUS_W = 2.0    # nm, width (derivation: docs/validation/paper-claims.md "Nucleus size")
NUCLEUS_L = 140.0  # nm, length: the longest that fits every case of the grid (R = 300 nm, X/Y = 0.25: outer end at 285.5 nm)
FORCE = 0.01       # eV/A upward per CG particle, 10x the 0.001 eV/A downward force


def nucleus(frm, to):
    return (f"{{ from_nm = [{fmt(frm[0])}, {fmt(frm[1])}], to_nm = [{fmt(to[0])}, {fmt(to[1])}], "
            f"width_nm = {fmt(NUCLEUS_W)}, force = {FORCE} }}")


def pair(x_across, y_along):
    """Two antiparallel nuclei along x whose tips are y_along apart along them (the paper's Y)
    and x_across apart across them (the paper's X)."""
    t = y_along / 2
    n1 = nucleus((-t - NUCLEUS_L, -x_across / 2), (-t, -x_across / 2))
    n2 = nucleus((t + NUCLEUS_L, x_across / 2), (t, x_across / 2))
    return f"[{n1}, {n2}]"


NUCLEUS_LINES = [
    f"Nuclei: {fmt(NUCLEUS_W)} nm wide, {fmt(NUCLEUS_L)} nm long (the same for every case: fixed",
    f"driving), pulled up with {FORCE} eV/A per CG particle against the 0.001 eV/A that pushes",
    "every particle down. The paper does not give their size. Why this one (docs/validation/",
    "paper-claims.md \"Nucleus size\"): the force balance caps the lifted area at ~10 A_n",
    "(measured here: 7.6-7.8 A_n for 1 x 40, 2 x 40 and 4 x 20 nm nuclei); a 1 nm wide nucleus",
    "spends all of it on a 0.7 nm high tent along itself and grows no wrinkle, a 4 nm wide one",
    "forks into two branches at ~45 deg, a 2 nm wide one grows a straight wrinkle forward (14 nm",
    "beyond a 40 nm nucleus after 40,000 steps, still growing); 140 nm is the longest nucleus",
    "that fits every case of the Fig. 2 grid. Measured: isolated on 300 x 100 nm it grows a",
    "straight wrinkle of xi = 28 nm (0.2 L_n; criterion met at 90,000 steps), shorter than the",
    "~100 nm that the paper's xi peak near R ~ 220 nm suggests: a finding, see that page.",
]


def nuclei_pairs_paper():
    radii = [20, 30, 40, 60, 80, 120, 160, 200, 230, 260, 300]
    ratios = [(0.25, "0.25"), (0.5, "0.5"), (1.0, "1"), (2.0, "2"), (4.0, "4")]
    labels, values = [], []
    for r in radii:
        for q, qs in ratios:
            y = r / math.sqrt(1 + q * q)
            x = q * y
            labels.append(f"R{r:03d}-XY{qs}")
            values.append("  " + pair(x, y))
    head = comment([
        "Nucleus pairs (paper Fig. 2, LaTeX numbering; issue 26 claim 3): 600 x 600 nm open",
        "monolayer, two antiparallel nuclei along x whose tips are X apart across them and Y apart",
        "along them (the paper's X and Y, Fig. 2a; R = sqrt(X^2 + Y^2)), on a grid of",
        "R = 20-300 nm x X/Y = 0.25, 0.5, 1, 2, 4 (X > Y and X < Y). The labels name R and X/Y.",
        *NUCLEUS_LINES,
        "Claims: join vs avoid over X/Y and R (a join threshold ~30 nm for X > Y, rising fast for",
        "X < Y); the extension xi = sqrt(mu^2 + nu^2) largest near R ~ 220-230 nm; mu/nu decreasing",
        "about linearly with R and independent of X/Y for R >~ 200 nm.",
        "Deciding metrics: `delam measure`'s pair joined/avoided, mu, nu, xi per wrinkle.",
        "Deciding subset (16 cases): X/Y = 2 at R = 20, 30, 40, 60 (the ~30 nm threshold);",
        "X/Y = 0.25 at R = 40, 80, 160 (the threshold rising for X < Y); X/Y = 1 at R = 160, 200,",
        "230, 260, 300 (the xi maximum); X/Y = 2, 4 at R = 200, 300 (mu/nu independent of X/Y).",
        *cost_lines(600, 600),
        f"{len(labels)} cases: CLUSTER-SIZED, use `delam study emit-slurm`.",
    ])
    body = ("schema = 1\nname = \"nuclei-pairs-paper\"\n"
            "description = \"Fig. 2: 600 x 600 nm monolayer, two antiparallel 2 x 100 nm nuclei, "
            "R = 20-300 nm x X/Y = 0.25-4\"\nsize = \"paper\"\ncluster_sized = true\n"
            "models = [\"coarse\"]\n\n[run]\ncoarse_integrator = \"fast\"\n\n[scenario]\n"
            "schema = 1\nname = \"nuclei-pairs-paper\"\n[scenario.sheet]\nsize_nm = [600, 600]\n"
            "boundary = \"open\"\n\n[axes.nuclei]\n"
            f"labels = [{', '.join(chr(34) + l + chr(34) for l in labels)}]\n"
            "values = [\n" + ",\n".join(values) + ",\n]\n")
    return head + body


def single_wrinkle_paper():
    x = y = 80 / math.sqrt(2)  # 56.57 nm: the paper's X = Y = 56.6 nm
    head = comment([
        "A single wrinkle's stress and an avoiding pair (paper Figs. 3 and 4, LaTeX numbering;",
        "issue 26 claim 4): 600 x 600 nm open monolayer.",
        "Group single: one nucleus along +x ending at the sheet centre. Claim (Fig. 3): the stress",
        "trace is tensile behind the tip and compressive ahead of it, concentrated at the tip, and",
        "cut off near the edges; deciding metric: the signs of Tr(sigma) on the along/across slices",
        "(`delam fvk --from-run`) and where they change sign relative to the edges.",
        f"Group pair: the avoiding pair at X = Y = {fmt(x)} nm (R = 80 nm). Claims (Fig. 4): the",
        "tips move around the saddle point of Tr(sigma) at the middle of the line joining them;",
        "sigma_zz ~ Tr(sigma) / 100 on the wrinkle boundary and zero outside; deciding metrics:",
        "the pair avoided (measure), the tip trajectories from the run's trajectory frames",
        "(`delam coarse snapshot DIR --frame K` + `delam measure`), max |sigma_zz| / max |Tr| on",
        "the boundary of h > 2 A.",
        *NUCLEUS_LINES,
        "Deciding subset: both cases (2).",
        *cost_lines(600, 600),
        "CLUSTER-SIZED, use `delam study emit-slurm`.",
    ])
    single = nucleus((-NUCLEUS_L, 0), (0, 0))
    body = ("schema = 1\nname = \"single-wrinkle-paper\"\n"
            "description = \"Figs. 3-4: one nucleus, and the avoiding pair at X = Y = 56.6 nm, on "
            "600 x 600 nm\"\nsize = \"paper\"\ncluster_sized = true\n\n[run]\n"
            "coarse_integrator = \"fast\"\n")
    for name, val, label in (("single", f"[{single}]", "one"), ("pair", pair(x, y), "X56.6-Y56.6")):
        body += (f"\n[[group]]\nname = \"{name}\"\nmodels = [\"coarse\"]\n[group.scenario]\n"
                 f"schema = 1\nname = \"single-wrinkle-paper\"\n[group.scenario.sheet]\n"
                 f"size_nm = [600, 600]\nboundary = \"open\"\n[group.axes.nuclei]\n"
                 f"labels = [\"{label}\"]\nvalues = [\n  {val},\n]\n")
    return head + body


if __name__ == "__main__":
    out = {
        "inputs/studies/four-particles-paper.toml": four_particles_paper(),
        "inputs/studies/four-particles-medium.toml": four_particles_medium(),
        "inputs/studies/four-particles-here.toml": four_particles_here(),
        "inputs/studies/four-particles-bisect-here.toml": four_particles_bisect_here(),
        "inputs/studies/four-particles-bisect2-here.toml": four_particles_bisect2_here(),
        "inputs/studies/nuclei-pairs-paper.toml": nuclei_pairs_paper(),
        "inputs/studies/single-wrinkle-paper.toml": single_wrinkle_paper(),
    }
    for path, text in out.items():
        with open(path, "w") as f:
            f.write(text)
        print(path)
