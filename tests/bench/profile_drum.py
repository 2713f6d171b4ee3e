"""Where the loop time of a scene goes: `perf record` of a LIGGGHTS run, its samples grouped.

    .venv/bin/python tests/bench/profile_drum.py [--scene drum|packing] [--model addon|stock] [--sigma 3] [--n 2]
                                                 [--rotate 0.05] [--binary build/liggghts] [--csv PATH]

The scenes of tests/bench/scene_bench.py at np 1:
- drum (default): N = 500, dt = 0.2 t_Rayleigh, 30 rpm, rotated for --rotate seconds from its cached settled
  bed (the bench prepares it, untimed, if it is missing);
- packing: the pour, N = 300, dt = 0.1 t_Rayleigh, --fill then --settle seconds (scene_bench's blocky pour);
  perf samples the whole run, the fill included, and "timed stage" is the settle stage's loop.
Runs the scene under `perf record` (sampling, no call graph), then sums the samples of each symbol into
groups by name: the add-on's gauge evaluations, surface geometry (ray distance, curvature, support points),
Newton, culling, pre-screens, gradient, the surface model wrapper and cache, the other contact models,
stock's superquadric solver, the integrator, neighbour lists, communication, libm and the rest. Prints the
groups as % of all samples of the LIGGGHTS process, and with --csv writes them. Needs `perf` (Debian package
linux-perf). A script that prints numbers, not a test.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd

import scene_bench

# First match wins; the patterns are matched against perf's demangled symbol names (they also cover the
# names of earlier builds, for --binary: contactGradient, boundingBoxesOverlap).
GROUPS = [
    (
        "add-on: culling",
        r"stillSeparated|stillApart|motionSince|rotationChordBound|unitQuaternion|issueCertificate|separationGap"
        r"|boundingBoxGap|storeCertificate|loadCertificate|largestExtent",
    ),
    (
        "add-on: pre-screens",
        r"prescreenPair|prescreenedContact|boundingBox|separatedAlong|supportFunction|dualFlatNorm",
    ),
    (
        "add-on: gradient",
        r"potentialGradient|contactGradient|CurvatureGradient|solveTransposed|solveMidwayAdjoint",
    ),
    (
        "add-on: Newton",
        r"runNewton|newtonStep|schurStep|LuFactors|solveLinear|solveSymmetric3|MidwaySystem::evaluate"
        r"|midwayJacobian|refinedColdStart|balancingMu|findCentreLinePoint|bisectWeightedGauges"
        r"|minimiseWeightedGauges",
    ),
    (
        "add-on: gauge evaluations",
        r"evaluateShapeFunction|evaluateGaugeBody|nestedGauge|pNorm2|euclideanGauge"
        r"|scaledGauge|flatNorm|equalBlockinessGauge|evaluateEqualBlockiness",
    ),
    (
        "add-on: surface points and curvature",
        r"distanceToSurface|surfaceAt|meanCurvature|pairContactAt|supportPoint"
        r"|rayQuadricRoot|levelSetMeanCurvature",
    ),
    (
        "add-on: solve driver and poses",
        r"solvePairContact|solveMidwayContact|withQuadric|makePose|rotateDiagonal"
        r"|sphereSphereContact",
    ),
    (
        "add-on: wrapper and cache",
        r"sqmidway::ParticleCache|SURFACE_SUPERQUADRIC_MIDWAY|ContactModels::SurfaceModel<6>",
    ),
    (
        "walls (fix wall/gran, meshes)",
        r"FixWallGran|TriMesh|MultiNodeMesh|resolveTri|contactWithPlane"
        r"|contactInsideCylinder|wallContactAt",
    ),
    (
        "stock superquadric contact",
        r"MathExtraLiggghtsNonspherical|Superquadric::|calc_contact_point|shape_function"
        r"|extended_overlap",
    ),
    (
        "integrator (nve/superquadric)",
        r"FixNVEAsphereBase|FixNVESuperquadric|no_squish|quat|dynamic_euler"
        r"|integrate_quaternion|implicitRotationUpdate|rotationUpdate",
    ),
    (
        "other contact models and pair loop",
        r"PairGran|Granular|ContactModels|pair_gran|mindlin|MINDLIN|CDT|Hertz"
        r"|HERTZ|TangentialModel|RollingModel|NormalModel",
    ),
    ("neighbour lists", r"Neighbor|NPair|NBin|NStencil|neigh"),
    ("communication", r"Comm|MPI|ompi|opal|pmix|mca_"),
    ("libm (sqrt, pow, cbrt, sincos)", r"^(__)?(pow|cbrt|sqrt|sincos|exp|log|atan2|cos|sin)|libm|__ieee754"),
]
# perf report --comm <binary> --sort dso,symbol: "  9.91%  liggghts  [.] symbol   -  -" (trailing srcline columns)
LINE = re.compile(r"^\s*([0-9.]+)%\s+(\S+)\s+\[[.k]\]\s+(.*?)(\s+-\s+-)?\s*$")


def group_of(symbol: str) -> str:
    for name, pattern in GROUPS:
        if re.search(pattern, symbol):
            return name
    return "rest"


def scene_deck(args, scratch: str) -> tuple[str, dict]:
    """The deck and its variables of the profiled run (scene_bench's)."""
    if args.scene == "packing":
        return "in.packing", scene_bench.packing_variables(args.model, args.sigma, args.n, scratch, args)
    bed = scene_bench.prepared_drum(args.model, args.sigma, args.n, args.drum_wall, args, args.binary)
    return "in.drum_periodic", scene_bench.rotation_variables(
        args.model, args.sigma, args.n, args.drum_wall, bed, scratch, args
    )


def profile(args) -> pd.DataFrame:
    with tempfile.TemporaryDirectory() as scratch:
        deck, variables = scene_deck(args, scratch)
        data = Path(scratch) / "perf.data"
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        cmd = [
            "perf",
            "record",
            "-F",
            "2000",
            "-o",
            str(data),
            "--",
            "mpirun",
            "-np",
            "1",
            str(args.binary),
            "-in",
            str(scene_bench.REPO / "inputs" / deck),
            "-log",
            str(Path(scratch) / "log.liggghts"),
        ]
        for name, value in dict(variables, root=scene_bench.REPO, thermo_every=100000).items():
            cmd += ["-var", name, str(value)]
        run = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=scratch)
        if run.returncode != 0:
            sys.exit(f"perf record failed:\n{run.stdout[-2000:]}\n{run.stderr[-2000:]}")
        loop = scene_bench.LOOP.findall(run.stdout)
        report = subprocess.run(
            [
                "perf",
                "report",
                "-i",
                str(data),
                "--stdio",
                "--no-children",
                "--sort",
                "dso,symbol",
                "--comm",
                args.binary.name[:15],
            ],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
    rows = []
    for line in report.splitlines():
        match = LINE.match(line)
        if match:
            rows.append(dict(percent=float(match.group(1)), dso=match.group(2), symbol=match.group(3)))
    table = pd.DataFrame(rows)
    if table.empty:
        sys.exit("perf report gave no samples")
    table["group"] = [
        group_of(s) if d != "[kernel.kallsyms]" else "kernel" for s, d in zip(table.symbol, table.dso, strict=True)
    ]
    total = table["percent"].sum()
    grouped = (table.groupby("group")["percent"].sum() * 100.0 / total).sort_values(ascending=False)
    if loop:
        print(f"timed stage: Loop time of {loop[-1][0]} s for {loop[-1][2]} steps with {loop[-1][3]} atoms")
    return grouped.rename("percent").reset_index(), table.sort_values("percent", ascending=False)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scene", choices=["drum", "packing"], default="drum")
    parser.add_argument("--model", default="addon")
    parser.add_argument("--sigma", type=float, default=3.0)
    parser.add_argument("--n", type=float, default=2.0, help="blockiness (n1 = n2)")
    parser.add_argument("--N", type=int, default=None, help="drum 500, packing 300")
    parser.add_argument(
        "--drum-wall", choices=["mesh", "primitive"], default="mesh", help="the STL shell or the analytic cylinder"
    )
    parser.add_argument("--dt-fraction", type=float, default=None, help="drum 0.2, packing 0.1")
    parser.add_argument("--fill", type=float, default=0.4)
    parser.add_argument("--settle", type=float, default=None, help="drum 0.1 (preparation), packing 0.05")
    parser.add_argument("--rotate", type=float, default=0.05)
    parser.add_argument("--binary", type=Path, default=scene_bench.LIGGGHTS)
    parser.add_argument("--csv", type=Path, default=None)
    parser.add_argument("--top", type=int, default=15, help="also print the N heaviest symbols")
    args = parser.parse_args()
    packing = args.scene == "packing"
    for name, drum, pour in (("N", 500, 300), ("dt_fraction", 0.2, 0.1), ("settle", 0.1, 0.05)):
        if getattr(args, name) is None:
            setattr(args, name, pour if packing else drum)
    args.binary = args.binary.resolve()
    grouped, symbols = profile(args)
    print(
        f"{args.scene}, {args.model} sigma {args.sigma:g} n {args.n:g}, {args.binary}: "
        "share of the LIGGGHTS process's samples"
    )
    for _, row in grouped.iterrows():
        print(f"  {row['percent']:5.1f} %  {row['group']}")
    print(f"heaviest {args.top} symbols:")
    for _, row in symbols.head(args.top).iterrows():
        print(f"  {row['percent']:5.1f} %  {row['symbol'][:110]}")
    if args.csv:
        grouped.to_csv(args.csv, index=False, float_format="%.2f")


if __name__ == "__main__":
    main()
