"""A run specification: one deck run with its -var values (Job), and what follows from them without
running it: the deck's declared variables and defaults, the time step, the simulated seconds, the
rotation time, the fill level and the Froude number. mk/cost.py estimates its CPU time; mk/joblist.py
runs it.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DECKS = REPO / "inputs"
DRUM_DECKS = ("in.drum_periodic", "in.drum_validation")  # lib/drum.in's stages, restart files and checkpoints
# the -var values a job's name shows, per deck (a deck not listed: sigma)
NAME_KEYS = {"in.drum_periodic": ("sigma", "rpm", "D"), "in.drum_validation": ("rpm",)}
GRAVITY = 9.81


@dataclass(frozen=True)
class Job:
    study: str  # what the run is for (a study, a family of the ablation)
    deck: str  # a file of inputs/
    variables: dict = field(hash=False)  # -var values
    replicate: int = 0  # k > 0: the k-th insertion seed of the same point, named ..._seed<k>
    label: str = ""  # a variant of the point whose variables the name keys do not show, named ..._<label>
    point: str = ""  # the point's name, if not made from the deck and its variables
    bed: str = ""  # drum decks: the folder (beside the job's) of a settled bed that several jobs rotate

    @property
    def name(self) -> str:
        if self.point:
            return f"{self.point}_seed{self.replicate}" if self.replicate else self.point
        keys = NAME_KEYS.get(self.deck, ("sigma",))
        name = f"{self.deck[3:]}_" + "_".join(f"{key}{self.variables[key]:g}" for key in keys)
        name += f"_{self.label}" if self.label else ""
        return f"{name}_seed{self.replicate}" if self.replicate else name

    @property
    def rotation_s(self) -> float:
        """Seconds of rotation (drum decks; 0 otherwise)."""
        return rotation_s(job_values(self)) if self.deck in DRUM_DECKS else 0.0

    @property
    def dt(self) -> float:
        return time_step(job_values(self))

    @property
    def fill_level(self) -> float:
        v = job_values(self)
        return fill_level(v["N"], v["D"], v["L"], v["r_eq"])

    @property
    def froude(self) -> float:
        v = job_values(self)
        return froude(v["rpm"], v["D"])

    @property
    def estimated_cpu_s(self) -> float:
        """mk/cost.py's estimate with its default costs (a plan passes measured ones to cost directly)."""
        from mk import cost  # cost builds on this module

        return cost.estimated_cpu_s(self)


DECLARATION = re.compile(r'^\s*variable\s+(\w+)\s+(index|string)\s+("[^"]*"|\S+)', re.M)
INCLUDE = re.compile(r"^\s*include\s+(\S+)", re.M)
REFERENCE = re.compile(r"\$\{(\w+)\}")


def deck_variables(deck: str, values: dict | None = None) -> dict:
    """The index-style variables (those -var sets) of an inputs/ deck and of the files it includes, with
    their defaults as text. Include paths are resolved with `values` first, then the decks' own index and
    string variables (${root} is the repository); an include whose path stays unresolved is passed over."""
    values = {key: str(value) for key, value in (values or {}).items()}
    strings, found, todo, seen = {"root": str(REPO)}, {}, [DECKS / deck], set()
    while todo:
        path = todo.pop(0)
        if path in seen or not path.exists():
            continue
        seen.add(path)
        text = path.read_text()
        for name, style, default in DECLARATION.findall(text):
            default = default.strip('"')
            if style == "index":
                found.setdefault(name, default)
            strings.setdefault(name, default)
        for target in INCLUDE.findall(text):
            resolved = REFERENCE.sub(lambda m: values.get(m[1], strings.get(m[1], m[0])), target)
            if "${" not in resolved:
                todo.append(Path(resolved))
    return found


def check_variables(job: Job, passed: dict) -> None:
    """A ValueError naming the -var values the job's deck does not declare (LIGGGHTS would ignore them)."""
    unknown = sorted(set(passed) - set(deck_variables(job.deck, passed)))
    if unknown:
        raise ValueError(f"{job.name}: inputs/{job.deck} declares no index variable {', '.join(unknown)}")


def job_values(job: Job) -> dict:
    """The job's -var values over its deck's defaults, as numbers where they are numbers."""

    def number(text):
        try:
            return float(text)
        except ValueError:
            return text

    return {
        key: number(str(value)) for key, value in {**deck_variables(job.deck, job.variables), **job.variables}.items()
    }


def rayleigh_time(r_eq: float, sigma: float, E: float, nu: float, density: float) -> float:
    """lib/shape.in's Rayleigh time: that of the smallest semi-axis of the equal-volume spheroid
    (a = b = r_eq sigma^-1/3, c = sigma a)."""
    a = r_eq * sigma ** (-1 / 3)
    shear_modulus = E / (2 * (1 + nu))
    return math.pi * min(a, sigma * a) * math.sqrt(density / shear_modulus) / (0.1631 * nu + 0.8766)


def time_step(v: dict) -> float:
    """lib/shape.in's dt: the user's, or dt_fraction x the Rayleigh time."""
    rayleigh = rayleigh_time(v["r_eq"], v["sigma"], v["E"], v["nu"], v["density"])
    return v["dt"] if v["dt"] > 0 else v["dt_fraction"] * rayleigh


def simulated_seconds(job: Job) -> float:
    """Fill, settle and (drum decks) rotation."""
    v = job_values(job)
    rotation = rotation_s(v) if job.deck in DRUM_DECKS else 0.0
    return v["fill_time"] + v["settle_time"] + rotation


def rotation_s(v: dict) -> float:
    """Seconds of rotation of a drum deck's -var values (revolutions at rpm)."""
    return seconds_of(v["revolutions"], v["rpm"])


def seconds_of(revolutions: float, rpm: float) -> float:
    """The time of `revolutions` turns at rpm."""
    return float(revolutions) * 60.0 / float(rpm)


def revolutions_in(seconds: float, rpm: float) -> float:
    """The turns in `seconds` at rpm."""
    return float(seconds) * float(rpm) / 60.0


def fill_level(particles, diameter, length, r_eq=0.002):
    """The paper's fill level: the particles' volume over the drum's (10000 particles of r_eq = 2 mm in
    D = 200 mm, L = 50 mm: 21.3 %; in D = 320 mm: 8.3 %)."""
    return particles * (4 / 3) * math.pi * r_eq**3 / (math.pi * diameter**2 / 4 * length)


def froude(rpm: float, diameter: float) -> float:
    """w^2 R / g of a drum of diameter D turning at rpm."""
    return (2 * math.pi * rpm / 60) ** 2 * (diameter / 2) / GRAVITY
