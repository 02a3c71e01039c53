#!/usr/bin/env python3
"""The decomposition of the 3D Ledsgård track's stiffness (docs/validation.md, "What stiffens
the thesis' 3D track").

Writes one case file per variant of the reduced thesis-sized Ledsgård model
(examples/ledsgard-3d-reduced.toml: the X2000 power car over 36 m of the thesis' track and
ground), runs `critvel fem` on each at 19 and 51 m/s, and prints the table of the rail's
largest deflection and rise at the receiver.

    python3 scripts/ledsgard_track_decomposition.py [--critvel target/release/critvel]
        [--only NAME ...] [--speeds 19 51] [--out out/decomposition]

Each variant changes one thing against the reference (the example as shipped); its
description and the edit it makes are in VARIANTS below.
"""
import argparse
import csv
import json
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
BASE = ROOT / "examples" / "ledsgard-3d-reduced.toml"


def replace(pattern, new):
    """An edit: replace one regular-expression match (exactly one must exist)."""

    def edit(text):
        out, n = re.subn(pattern, new, text, count=1, flags=re.M | re.S)
        if n != 1:
            raise SystemExit(f"pattern not found: {pattern}")
        return out

    return edit


def append(block):
    return lambda text: text + "\n" + block + "\n"


def chain(*edits):
    def edit(text):
        for e in edits:
            text = e(text)
        return text

    return edit


LENGTH = 36.0  # m, the reduced model's length
FIRST, SPACING, WIDTH, HALF_LENGTH, HEIGHT = 0.45, 0.6, 0.3, 1.25, 0.2  # the sleepers (m)


def sleeper_x():
    """The sleepers' centres (m), one per pad."""
    xs, x = [], FIRST
    while x < LENGTH:
        xs.append(round(x, 6))
        x += SPACING
    return xs


def region(name, lo, hi, material):
    lo = ", ".join(f"{v:g}" for v in lo)
    hi = ", ".join(f"{v:g}" for v in hi)
    return f'[[fem.regions]]\nname = "{name}"\nmin = [{lo}]\nmax = [{hi}]\n{material}\n'


def sleepers_as_hexahedra(youngs, density):
    """The sleepers as elastic hexahedra of their own material (no [fem.sleepers]: each pad
    rests on the node under the rail, the top of its sleeper)."""
    mat = f"youngs_modulus = {youngs:g}\npoisson_ratio = 0.2\ndensity = {density:g}"
    blocks = [
        region(f"sleeper {n + 1}", [x - WIDTH / 2, 0, 0], [x + WIDTH / 2, HALF_LENGTH, HEIGHT], mat)
        for n, x in enumerate(sleeper_x())
    ]
    return chain(replace(r"^\[fem\.sleepers\].*?(?=^\[\[)", ""), append("\n".join(blocks)), HALF_X)


# Half the elements along the track (0.15 m): a node at each pad, the centre of its sleeper,
# where the pads of sleepers as hexahedra must rest.
HALF_X = replace(r"^x_element = 0.3", "x_element = 0.15")


def crib_and_shoulder_void():
    """The ballast beside the sleepers (crib between them, shoulder beyond their ends) made
    void over the sleepers' height: the sleepers rest on the ballast below, not bonded at
    their sides."""
    blocks, start = [], 0.0
    for n, x in enumerate(sleeper_x()):
        if x - WIDTH / 2 > start + 1e-9:
            blocks.append(region(f"crib {n + 1}", [start, 0, 0], [x - WIDTH / 2, HALF_LENGTH, HEIGHT], "void = true"))
        start = x + WIDTH / 2
    if start < LENGTH - 1e-9:
        blocks.append(region("crib end", [start, 0, 0], [LENGTH, HALF_LENGTH, HEIGHT], "void = true"))
    blocks.append(region("shoulder", [0, HALF_LENGTH, 0], [LENGTH, 1.75, HEIGHT], "void = true"))
    return append("\n".join(blocks))


# The sleeper's concrete (thesis Table 6.1: 30 GPa); the density that gives the 294 kg of
# Table 5.1 in the 0.3 m x 2.5 m x 0.2 m box.
CONCRETE_E, SLEEPER_RHO = 30e9, 294.0 / (WIDTH * 2 * HALF_LENGTH * HEIGHT)
BALLAST_E, BALLAST_RHO = 124e6, 1800.0

# The marine clay continued to 30 m below the ballast's top (fixed base there; 1.2 m elements
# below 15 m).
DEEP = replace(
    r'(name = "marine clay"\nthickness = 10.0\nelement_size = 0.6\n(?:.*?\n){4})',
    '\\1\n[[fem.layers]]\nname = "marine clay (deep)"\nthickness = 15.0\nelement_size = 1.2\n'
    'youngs_modulus = 24.5e6\npoisson_ratio = 0.498\ndensity = 1470.0\ndamping = 0.07\n',
)

# (name, what it changes, edit)
VARIANTS = [
    ("reference", "the thesis' track as shipped in the reduced model: rigid sleepers (in translation) embedded in the ballast box, bonded to the crib and shoulder, a fixed base 15 m down", lambda t: t),
    ("sleepers-flexible", "the sleepers a massive footprint on the ballast top, no stiffness (eq. 4.3's strip)",
     replace(r'^half_length = 1.25\nheight = 0.2', 'kind = "flexible"\nhalf_length = 1.25')),
    ("sides-free", "`[fem.sleepers] sides = \"free\"`, the default since issue 28: the program leaves the crib and shoulder out",
     replace(r'^sides = "bonded"[^\n]*\n', '')),
    ("new-track", "sides free and the marine clay to a fixed base 30 m down (examples/ledsgard-3d-daf.toml's model)",
     chain(replace(r'^sides = "bonded"[^\n]*\n', ''), DEEP)),
    ("reference-x0.15", "the reference with 0.15 m elements along the track (the mesh of the sleepers as hexahedra)", HALF_X),
    ("sleepers-elastic", "the sleepers elastic concrete hexahedra (30 GPa, nu 0.2), bonded",
     sleepers_as_hexahedra(CONCRETE_E, SLEEPER_RHO)),
    ("sleepers-embedded-region", "an embedded region: the host ballast keeps its stiffness and mass and the sleeper's are added (conforming host)",
     sleepers_as_hexahedra(CONCRETE_E + BALLAST_E, SLEEPER_RHO + BALLAST_RHO)),
    ("interface-resting", "the sleepers bonded at their base only: the crib and shoulder ballast over their height void",
     crib_and_shoulder_void()),
    ("interface-resting-x0.15", "the sleepers bonded at their base only, on 0.15 m elements along the track",
     chain(crib_and_shoulder_void(), HALF_X)),
    ("sleepers-elastic-resting", "elastic concrete sleepers bonded at their base only (crib and shoulder void)",
     chain(sleepers_as_hexahedra(CONCRETE_E, SLEEPER_RHO), crib_and_shoulder_void())),
    ("new-track-elastic-sleepers", "the new track (free sides, 30 m deep) with the sleepers elastic concrete hexahedra",
     chain(sleepers_as_hexahedra(CONCRETE_E, SLEEPER_RHO), crib_and_shoulder_void(), DEEP)),
    ("new-track-beam-sleepers", "the new track with the sleepers bodies that pitch and bend: `bending = \"beam\"`, 30 GPa, two symmetric free-free modes",
     chain(replace(r'^sides = "bonded"[^\n]*\n', 'bending = "beam"\n'), DEEP)),
    ("new-track-beam-sleepers-3-modes", "as `new-track-beam-sleepers` with three bending modes",
     chain(replace(r'^sides = "bonded"[^\n]*\n', 'bending = "beam"\nmodes = 3\n'), DEEP)),
    ("beam-sleepers-resting", "the sleepers bodies that pitch and bend, free sides, fixed base 15 m down (against `sleepers-elastic-resting`)",
     replace(r'^sides = "bonded"[^\n]*\n', 'bending = "beam"\n')),
    ("interface-resting-crib-mass", "bonded at their base only, the crib's ballast mass added to the sleepers (294 + 270 kg)",
     chain(crib_and_shoulder_void(), replace(r"^mass = 294.0", "mass = 564.0"))),
    # The ballast as a granular layer: the same constrained (oedometric) modulus, which eq.
    # 4.1's column carries, with a quarter of the shear modulus (44 -> 11 MPa: E 32.7 MPa,
    # nu 0.478).
    ("ballast-quarter-shear", "the ballast's shear modulus a quarter, its constrained modulus kept (E 32.7 MPa, nu 0.478)",
     replace(r'(name = "ballast"\nthickness = 0.5\nelement_size = 0.2\n)youngs_modulus = 124e6\npoisson_ratio = 0.40',
             r'\1youngs_modulus = 32.7e6\npoisson_ratio = 0.478')),
    ("damping-table-6.2", "Rayleigh alpha and beta as Table 6.2 prints them (beta in s)",
     chain(replace(r'(name = "crust".*?)damping = 0.07', r'\1rayleigh_alpha = 0.365\nrayleigh_beta = 0.006'),
           replace(r'(name = "organic clay".*?)damping = 0.04', r'\1rayleigh_alpha = 0.209\nrayleigh_beta = 0.0035'),
           replace(r'(name = "marine clay".*?)damping = 0.07', r'\1rayleigh_alpha = 0.365\nrayleigh_beta = 0.006'))),
    ("base-absorbing", "Lysmer dashpots at the base (15 m) instead of a fixed base",
     replace(r'^(stiffness_damping = )', 'base = "absorbing"\n\\1')),
    ("base-30m", "the marine clay to 30 m below the ballast's top (fixed base there; 1.2 m elements below 15 m)", DEEP),
    ("base-50m", "the marine clay to 50 m below the ballast's top, the site's soft clay (1.2 m elements below 15 m)",
     chain(DEEP, replace(r'(name = "marine clay \(deep\)"\n(?:.*?\n){5}damping = 0.07\n)',
                         '\\1\n[[fem.layers]]\nname = "marine clay (deeper)"\nthickness = 20.0\nelement_size = 1.2\n'
                         'youngs_modulus = 24.5e6\npoisson_ratio = 0.498\ndensity = 1470.0\ndamping = 0.07\n'))),
    ("damping-1-5Hz", "the damping ratios of Table 6.2 held at 1 and 5 Hz (the band of the rail's deflection) instead of 5 and 20 Hz",
     replace(r'^damping_frequencies = \[5.0, 20.0\]', 'damping_frequencies = [1.0, 5.0]')),
    ("ballast-full-width", "the ballast a full-width layer (no air beside it)",
     replace(r'\[\[fem.regions\]\]\nname = "air beside the ballast"\n(?:.*?\n){3}', '')),
    ("embankment-full-width", "the embankment a full-width layer (no air beside it)",
     replace(r'\[\[fem.regions\]\]\nname = "air beside the embankment"\n(?:.*?\n){3}', '')),
    ("domain-wider", "the model 30 m wide instead of 20 m",
     chain(replace(r'^width = 20.0', 'width = 30.0'), replace(r'max = \[36.0, 20.0, 0.5\]', 'max = [36.0, 30.0, 0.5]'),
           replace(r'max = \[36.0, 20.0, 1.0\]', 'max = [36.0, 30.0, 1.0]'))),
    ("mesh-halved", "every element size halved (0.15 m along, 0.125 m across, half each layer's)",
     chain(replace(r'^x_element = 0.3', 'x_element = 0.15'), replace(r'^y_element = 0.25', 'y_element = 0.125'),
           replace(r'^y_element_max = 0.6', 'y_element_max = 0.3'),
           lambda t: re.sub(r'^element_size = ([0-9.]+)', lambda m: f"element_size = {float(m.group(1)) / 2:g}", t, flags=re.M),
           replace(r'^element_length = 0.15', 'element_length = 0.075'))),
]


def run(critvel, case, out):
    r = subprocess.run(
        [critvel, "fem", str(case), "--out", str(out), "--json", "--force"],
        capture_output=True,
        text=True,
    )
    if r.returncode != 0:
        return None, r.stderr.strip().splitlines()[-1] if r.stderr else "failed"
    summary = json.loads(r.stdout)
    with open(out / "receivers.csv") as f:
        rows = list(csv.DictReader(f))
    col = next(c for c in rows[0] if c.startswith("rail"))
    values = [float(row[col]) for row in rows]
    return (max(values), -min(values), summary["wall_time"], summary["time_step"]), None


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--critvel", default=str(ROOT / "target" / "release" / "critvel"))
    p.add_argument("--only", nargs="*")
    p.add_argument("--speeds", nargs="*", type=float, default=[19.0, 51.0])
    p.add_argument("--out", default=str(ROOT / "out" / "decomposition"))
    a = p.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    base = BASE.read_text()
    print("| variant | speed (m/s) | rail down (mm) | rail up (mm) | soil step (s) | wall (s) |")
    print("|---|---|---|---|---|---|")
    for name, what, edit in VARIANTS:
        if a.only and name not in a.only:
            continue
        for v in a.speeds:
            text = edit(base)
            text = re.sub(r"^speed = .*$", f"speed = {v}", text, count=1, flags=re.M)
            # the power car passes the receiver at 18 m: (18 m + 14.8 m) / v, and 0.1 s more
            duration = round(32.8 / v + 0.1, 3)
            text = re.sub(r"^duration = .*$", f"duration = {duration}", text, count=1, flags=re.M)
            case = out / f"{name}-{v:g}.toml"
            case.write_text(text)
            res, err = run(a.critvel, case, out / f"{name}-{v:g}")
            if res is None:
                print(f"| {name} | {v:g} | failed: {err} | | | |")
            else:
                down, up, wall, dt = res
                print(f"| {name} | {v:g} | {down*1e3:.3f} | {up*1e3:.3f} | {dt:.3g} | {wall:.0f} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
