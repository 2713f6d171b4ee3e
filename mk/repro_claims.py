"""Scale repro of mk/study.py: the paper's claims, the runs that test them, their run order and cost.

Each claim of Wang & Ji 2019 (sections 4-5) names the points that test it; every point runs once per
insertion seed of SEEDS, with the paper's model (the add-on; spheres on atom_style sphere), the paper's
fill level in the 100 mm drum, and at least 10 s of rotation (longer until the Lacey index stays above
0.9, mk/study_analysis.py). A run shared by several claims is defined once. Verdicts: mk/verdicts.py.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from mk import joblist
from mk.joblist import Job

PAPER_DIAMETERS = [0.20, 0.22, 0.24, 0.28, 0.32]  # fill levels 22 % ... 8 % in the paper

R_EQ = 0.002  # the paper's equal-volume radius (m)


def fill_level(particles: int, diameter: float, length: float, r_eq: float = R_EQ) -> float:
    """The paper's fill level: the particles' volume over the drum's. Its 10000 particles in D = 200 mm,
    L = 50 mm give 21.3 %, and 8.3 % in D = 320 mm: its 8-22 %. The bed itself, at a packing fraction of
    about 0.6, takes 1/0.6 of that."""
    return particles * (4 / 3) * math.pi * r_eq**3 / (math.pi * diameter**2 / 4 * length)


def particles_for_fill(level: float, diameter: float, length: float, r_eq: float = R_EQ) -> int:
    return round(level / fill_level(1, diameter, length, r_eq))


# repro: the paper's fill level in the 100 mm drum with a 20 mm slice (1000 particles)
REPRO_N = particles_for_fill(fill_level(10000, 0.20, 0.05), 0.10, 0.02)
ROTATION_S = 10.0  # at least: the paper averages its kinetic energies over 3-10 s of rotation
SEEDS = (32452843, 15485863, 67867967)  # insertion seeds: the decks' default, then the ablation's replicates'
REPRO_E = 1e8  # E_r needs >= 100 MPa (docs/model-reduction.md); one stiffness lets every run serve every claim

# repro's drum wall is the analytic cylinder: spheroids sigma 3 falling onto the STL shell left the drum
# during the fill (at 5 and 100 MPa), not from the cylinder; the ablation found both walls alike
REPRO_SCALE = dict(
    drum=dict(
        N=REPRO_N,
        L=0.02,
        E=REPRO_E,
        fill_time=1.0,
        settle_time=0.3,
        thermo_every=20000,
        checkpoint_every_s=0.5,
        drum_wall="primitive",
    ),
    packing=dict(N=REPRO_N, W=0.03, E=REPRO_E),
    diameter_factor=0.5,
    slurm_ntasks=1,
)


# ---------------------------------------------------------------- repro: the paper's claims


@dataclass(frozen=True)
class Difference:
    """metric(a) - metric(b), over the replicates of two points, has the claimed sign (+1: a is larger)."""

    metric: str
    a: Job
    b: Job
    sign: int = 1


@dataclass(frozen=True)
class Trend:
    """The least-squares slope of metric against the variable x, over every replicate of the points, has
    the claimed sign."""

    metric: str
    x: str
    points: tuple
    sign: int = 1


@dataclass(frozen=True)
class Claim:
    name: str
    study: str  # what its runs are for: validation | rpm | fill | sigma | energy | velocity | packing | rolling
    statement: str  # the paper's, in short
    points: tuple  # Jobs without a seed; each runs once per seed of SEEDS
    tests: tuple = ()  # Differences and Trends; the claim holds if all agree (postprocess.replicates)
    no_verdict: str = ""  # why the runs cannot give a verdict, if they cannot


def addon_model(sigma: float) -> str:
    """The paper's contact laws: on atom_style sphere for spheres (the same laws, 16x cheaper per step)."""
    return "sphere_addon" if sigma == 1.0 else "addon"


def drum_point(sigma: float, rpm: float, diameter: float | None = None) -> Job:
    diameter = diameter or PAPER_DIAMETERS[0] * REPRO_SCALE["diameter_factor"]
    return Job(
        "",
        "in.drum_periodic",
        dict(
            REPRO_SCALE["drum"],
            sigma=sigma,
            rpm=rpm,
            D=diameter,
            revolutions=ROTATION_S * rpm / 60,
            model=addon_model(sigma),
        ),
    )


def validation_point(rpm: float) -> Job:
    """The deck's Table 1 but for E (100 MPa, dt 0: 0.1 Rayleigh time, instead of 1 GPa at 1e-6 s)."""
    return Job(
        "",
        "in.drum_validation",
        dict(
            model="addon",
            E=REPRO_E,
            dt=0,
            rpm=rpm,
            revolutions=ROTATION_S * rpm / 60,
            thermo_every=20000,
            checkpoint_every_s=0.5,
        ),
    )


def packing_point(sigma: float) -> Job:
    return Job("", "in.packing", dict(REPRO_SCALE["packing"], sigma=sigma, model=addon_model(sigma)))


def peak(metric: str, points: tuple, at: float) -> tuple:
    """The shape of Fig. 8 on one side of the sphere (points: the sphere first): the point of sigma `at`
    exceeds each other point, every spheroid exceeds the sphere, and beyond the peak the metric falls
    away from it (of two points past the peak, the nearer one is larger)."""
    sigma = {point: point.variables["sigma"] for point in points}
    top, sphere = next(p for p in points if sigma[p] == at), points[0]
    tests = [Difference(metric, top, point) for point in points if point is not top]
    tests += [Difference(metric, point, sphere) for point in points if point not in (top, sphere)]
    beyond = sorted((p for p in points if abs(sigma[p] - 1) > abs(at - 1)), key=lambda p: abs(sigma[p] - 1))
    tests += [Difference(metric, near, far) for near, far in zip(beyond, beyond[1:], strict=False)]
    return tuple(tests)


def rolling_point(mu_r: float) -> Job:
    """Spheres at 30 rpm with rolling friction mu_r (the paper gives none; the decks' default is 0.01)."""
    point = drum_point(1.0, 30)
    if mu_r == 0.01:
        return point
    return replace(point, variables=dict(point.variables, mu_r=mu_r), label=f"mu_r{mu_r:g}")


def claims() -> list[Claim]:
    """The claims of Wang & Ji 2019, each with the points that test it, the most telling first (the ends of a
    sweep), and the comparisons that decide it. The sigma sweeps split at the sphere into the prolate and
    the oblate side, which the paper's peaks (1.5 and 0.75) make separate claims."""
    rate = "mixing_rate_per_s"
    rpms = (20, 50, 30, 40)
    diameters = [round(PAPER_DIAMETERS[k] * REPRO_SCALE["diameter_factor"], 4) for k in (0, 4, 2, 1, 3)]
    sides = {"prolate": (1.0, 1.5, 3.0, 2.0), "oblate": (1.0, 0.75, 0.5, 0.25)}
    peaks = {"prolate": 1.5, "oblate": 0.75}
    peak_text = {"prolate": "rises from spheres to a peak at 1.5, falls beyond", "oblate": "peaks at 0.75"}
    validation = (validation_point(20), validation_point(40))
    found = [
        Claim(
            "validation",
            "validation",
            "Fig. 3: M(t) of the validation drum follows the experiment at 20 and 40 rpm",
            validation,
            no_verdict="the experiment's M(t) (the paper's ref. 31) is not available as data here",
        )
    ]
    for sigma in (1.0, 0.5, 3.0):
        points = tuple(drum_point(sigma, rpm) for rpm in rpms)
        found.append(
            Claim(
                f"rate_vs_rpm_sigma{sigma:g}",
                "rpm",
                f"Fig. 6c: R_m rises with rpm (sigma {sigma:g})",
                points,
                (Trend(rate, "rpm", points),),
            )
        )
    at_rpm = {rpm: [drum_point(sigma, rpm) for sigma in (1.0, 0.5, 3.0)] for rpm in rpms}
    found.append(
        Claim(
            "spheroids_mix_faster",
            "rpm",
            "Fig. 6c: at each speed (20-50 rpm), spheroids (0.5, 3) mix faster than spheres",
            tuple(point for points in at_rpm.values() for point in points),
            tuple(Difference(rate, other, points[0]) for points in at_rpm.values() for other in points[1:]),
        )
    )
    at_fill = {d: [drum_point(sigma, 30, d) for sigma in (1.0, 1.5)] for d in diameters}
    for k, sigma in enumerate((1.0, 1.5)):
        points = tuple(pair[k] for pair in at_fill.values())
        found.append(
            Claim(
                f"rate_vs_fill_sigma{sigma:g}",
                "fill",
                f"Fig. 7: R_m falls as the fill level rises, 8-21 % (sigma {sigma:g}, 30 rpm)",
                points,
                (Trend(rate, "fill_level", points, sign=-1),),
            )
        )
    found.append(
        Claim(
            "fill_spheroids_mix_faster",
            "fill",
            "Fig. 7: at each fill level, spheroids (1.5) mix faster than spheres (30 rpm)",
            tuple(point for pair in at_fill.values() for point in pair),
            tuple(Difference(rate, spheroid, sphere) for sphere, spheroid in at_fill.values()),
        )
    )
    for rpm in (30, 50):
        for side, sigmas in sides.items():
            points = tuple(drum_point(sigma, rpm) for sigma in sigmas)
            found.append(
                Claim(
                    f"rate_vs_sigma_{side}_rpm{rpm}",
                    "sigma",
                    f"Fig. 8a: R_m {peak_text[side]} ({rpm} rpm)",
                    points,
                    peak(rate, points, peaks[side]),
                )
            )
            sphere, others = points[0], points[1:]
            found.append(
                Claim(
                    f"energy_{side}_rpm{rpm}",
                    "energy",
                    f"Fig. 11: E_t higher and E_r lower than spheres' over 3-10 s ({rpm} rpm)",
                    points,
                    tuple(Difference("mean_translational_energy_J", other, sphere) for other in others)
                    + tuple(Difference("mean_rotational_energy_J", other, sphere, sign=-1) for other in others),
                )
            )
    for side, sigmas in sides.items():
        points = tuple(packing_point(sigma) for sigma in sigmas)
        found.append(
            Claim(
                f"packing_{side}",
                "packing",
                f"Fig. 8b: the packing fraction {peak_text[side]} (poured bed, periodic box)",
                points,
                peak("packing", points, peaks[side]),
            )
        )
        # the paper's Fig. 8b is C0, the settled drum bed before rotation: the 30 rpm drum jobs have it
        points = tuple(drum_point(sigma, 30) for sigma in sigmas)
        found.append(
            Claim(
                f"initial_packing_{side}",
                "packing",
                f"Fig. 8b: C0, the settled drum bed's packing fraction, {peak_text[side]}",
                points,
                peak("initial_packing_fraction", points, peaks[side]),
            )
        )
    layers = {rpm: [drum_point(sigma, rpm) for sigma in (1.0, 0.5, 3.0)] for rpm in (30, 50)}
    # the flowing/static interface at mid-chord, where the up-slope speed changes sign (the depths where the
    # motion departs from the wall's by a fraction of |omega| R are not found where the bed slips on the wall)
    depth = "zero_velocity_depth_m"
    found.append(
        Claim(
            "velocity_layers",
            "velocity",
            "Fig. 9: the flowing layer is deeper and its surface faster for spheroids (0.5, 3) than for "
            "spheres, and deeper at higher rpm",
            tuple(point for points in layers.values() for point in points),
            tuple(Difference(depth, other, points[0]) for points in layers.values() for other in points[1:])
            + tuple(
                Difference("surface_speed_m_per_s", other, points[0])
                for points in layers.values()
                for other in points[1:]
            )
            + tuple(Trend(depth, "rpm", (layers[30][k], layers[50][k])) for k in range(3)),
        )
    )
    without, default = rolling_point(0.0), rolling_point(0.01)
    found.append(
        Claim(
            "rolling_friction",
            "rolling",
            "not the paper's: how much R_m and the dynamic angle of repose move between mu_r = 0 and 0.01 "
            "(spheres, 30 rpm)",
            (default, without),
            (Difference(rate, default, without), Difference("flowing_layer_angle_deg", default, without)),
            no_verdict="a check of the decks' choice, not a claim of the paper: the differences are reported",
        )
    )
    return found


def claim_jobs(claim: Claim) -> list[Job]:
    return [
        replace(point, study=claim.study, variables=dict(point.variables, seed=seed), replicate=k)
        for point in claim.points
        for k, seed in enumerate(SEEDS, 1)
    ]


def priority_order(found: list[Claim]) -> list[tuple[Claim, list[Job]]]:
    """Each claim with the runs it adds, cheapest remaining claim first: repeatedly the claim whose runs not
    yet listed cost least (joblist.estimated_cpu_s; ties: list order), its runs seed by seed (the first
    seed of every point, then the second, ...), so that each comparison has an estimate after one round
    and an interval after two. Shortest first makes the mean time until a claim is complete the least; a
    run that several claims share is listed once, for the first."""
    cost = {job.name: joblist.estimated_cpu_s(job) for claim in found for job in claim_jobs(claim)}
    listed, order, remaining = set(), [], list(found)
    while remaining:
        claim = min(remaining, key=lambda c: sum(cost[job.name] for job in claim_jobs(c) if job.name not in listed))
        new = sorted((job for job in claim_jobs(claim) if job.name not in listed), key=lambda job: job.replicate)
        listed.update(job.name for job in new)
        order.append((claim, new))
        remaining.remove(claim)
    return order


def plan_table(jobs: list[Job], found: list[Claim]):
    """Per job in run order: its point, simulated time, estimated CPU hours (np 1), the running total, and
    the claims complete once it has run."""
    import pandas as pd

    index = {job.name: k for k, job in enumerate(jobs)}
    complete = {}
    for claim in found:
        complete.setdefault(max(index[job.name] for job in claim_jobs(claim)), []).append(claim.name)
    rows = []
    for k, job in enumerate(jobs):
        v = joblist.job_values(job)
        rows.append(
            dict(
                index=k,
                name=job.name,
                study=job.study,
                model=v["model"],
                N=int(v["N"]),
                D=v.get("D", math.nan),
                rpm=v.get("rpm", math.nan),
                sigma=v["sigma"],
                E=v["E"],
                seed=job.replicate,
                simulated_s=joblist.simulated_seconds(job),
                dt=joblist.time_step(v),
                cpu_h=joblist.estimated_cpu_s(job) / 3600,
                complete=" ".join(complete.get(k, [])),
            )
        )
    table = pd.DataFrame(rows)
    table.insert(table.columns.get_loc("cpu_h") + 1, "cumulative_cpu_h", table["cpu_h"].cumsum())
    return table


def print_plan(jobs: list[Job], found: list[Claim], output: str | None) -> None:
    table = plan_table(jobs, found)
    print(table.to_string(index=False, float_format=lambda x: f"{x:.4g}", na_rep="-"))
    unknown = table[table["cpu_h"].isna()]
    print(
        f"study: {len(table)} jobs, {table['cpu_h'].sum():.0f} CPU hours estimated at np 1"
        + (
            f"; no cost measured for the {len(unknown)} jobs of model {', '.join(sorted(set(unknown['model'])))}"
            if len(unknown)
            else ""
        )
    )
    if output:
        table.to_csv(output, index=False, float_format="%.6g")
        print(f"study: wrote {output}")
