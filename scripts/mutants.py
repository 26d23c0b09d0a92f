#!/usr/bin/env python3
"""The mutation check: faults planted on purpose, each built and run against the unit tests.

Each fault below changes one exact piece of the source (found exactly once, or the check
stops); the sources are copied to build/mutants/src first, so the working tree is never
touched. A fault is caught when a test of the named binaries fails; the first failing test
is reported. Run by `bash scripts/dev.sh mutants` (outside CI: some 20 rebuilds); the
table it prints goes to docs/tests.md with its date and machine. The two-engine LAMMPS
tests are skipped (ADDEDMASS_SKIP_LAMMPS), so no fault is caught by a second engine.

Usage: scripts/mutants.py [--only NAME[,NAME...]] [--jobs N]
"""
import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
WORK = ROOT / "build" / "mutants"
SRC = WORK / "src"
BUILD = WORK / "build"

ENGINE = "dem/src/engine.cpp"
CONTACT = "dem/include/addedmass/dem/contact.hpp"

# (name, what the fault is, file, original text, planted text, test binaries)
MUTANTS = [
    # The contact law.
    ("law-doubled-damping", "the damping term of the law doubled", CONTACT,
     "V(damping.coefficient) * overlap_rate", "V(2.0 * damping.coefficient) * overlap_rate", ["dem_tests"]),
    ("law-linear-elasticity", "k z instead of k z^(3/2)", CONTACT,
     "V(elastic.stiffness) * overlap, root_overlap,", "V(elastic.stiffness) * overlap, V(1.0),", ["dem_tests"]),
    ("law-no-clamp", "the clamped rule lets the force pull", CONTACT,
     "return LaneOps<V>::max(f, V(0.0));", "return f;", ["dem_tests"]),
    ("law-stiffness", "k = E sqrt(d) instead of E sqrt(d) / 2", "model/src/contact_law.cpp",
     "return youngs_modulus * std::sqrt(grain_diameter) / 2.0;", "return youngs_modulus * std::sqrt(grain_diameter);", ["dem_tests"]),
    ("model-law-doubled-damping", "the model's law (lambda's calibration) with its damping doubled", "model/src/contact_law.cpp",
     "return std::fma(elastic.stiffness * overlap, root_overlap, damping.coefficient * overlap_rate);",
     "return std::fma(elastic.stiffness * overlap, root_overlap, 2.0 * damping.coefficient * overlap_rate);", ["dem_tests"]),
    # The contact geometry.
    ("pair-rate-sign", "the pair's overlap rate with its x part reversed", ENGINE,
     "Ops::fma(vxj - vxi, ux, (vyj - vyi) * uy)", "Ops::fma(vxi - vxj, ux, (vyj - vyi) * uy)", ["dem_tests"]),
    ("wall-overlap", "a wall on the far side measures its overlap without the radius", ENGINE,
     "q + ri - position) * factor", "q - position) * factor", ["dem_tests"]),
    ("disk-reach", "the intruder's reach without the grain's radius", ENGINE,
     "const V reach = ri + V(disk.radius);", "const V reach = V(disk.radius);", ["dem_tests"]),
    ("disk-reaction-sign", "the force on the intruder with the wrong sign", ENGINE,
     "rx = -f * ux;  // the reaction on the disk", "rx = f * ux;  // the reaction on the disk", ["dem_tests"]),
    # The integrator.
    ("gravity-sign", "gravity pointing up", ENGINE,
     "Ops::fma(fy, V(inverse_mass), V(-gravity))", "Ops::fma(fy, V(inverse_mass), V(gravity))", ["dem_tests"]),
    ("drift-old-velocity", "positions drift with the old velocity (explicit Euler)", ENGINE,
     "const V new_x = Ops::fma(V(dt), new_vx, xi);", "const V new_x = Ops::fma(V(dt), vxi, xi);", ["dem_tests"]),
    ("intruder-half-speed", "the intruder moves at half its velocity", ENGINE,
     "    d.body.x += config_.time_step * d.body.vx;\n", "    d.body.x += 0.5 * config_.time_step * d.body.vx;\n", ["dem_tests"]),
    # The neighbour lists.
    ("search-without-skin", "the neighbour search without the skin", ENGINE,
     "const double ri = radius[i] + skin;", "const double ri = radius[i];", ["dem_tests"]),
    ("search-one-column", "the search misses the column to the right", ENGINE,
     "last_column = std::min(columns - 1, cx + 1);", "last_column = std::min(columns - 1, cx);", ["dem_tests"]),
    ("rebuild-late", "the lists rebuilt only after grains moved two skins", ENGINE,
     "  rebuild_due_ = moved > half_skin_squared();\n", "  rebuild_due_ = moved > 16.0 * half_skin_squared();\n", ["dem_tests"]),
    # The estimators.
    ("fam-initial-only", "F_AM = <F>_tau - F_Si instead of - (F_Si + F_Sf) / 2", "compare/src/analysis/estimators.cpp",
     "a.added_mass_force = a.ramp_mean - 0.5 * (a.initial.force.mean + a.final_.force.mean);",
     "a.added_mass_force = a.ramp_mean - a.initial.force.mean;", ["compare_tests"]),
    ("impulse-over-travel", "the impulse divided by twice the ramp's duration", "compare/src/analysis/estimators.cpp",
     "out.added_mass_force = out.impulse / a.ramp_duration;", "out.added_mass_force = out.impulse / (2.0 * a.ramp_duration);",
     ["compare_tests"]),
    ("clock-from-ramp-start", "the one-clock F_Sf window timed from the ramp's start, not its end", "compare/src/analysis/estimators.cpp",
     "const double change_end = timed ? model::change_end_time(r.scene.motion) : 0.0;",
     "const double change_end = timed ? r.scene.motion.ramp_start : 0.0;", ["compare_tests"]),
    ("two-times-one-weight", "the two-time kernel's C_AM only its slower weight", "compare/src/analysis/kernel.cpp",
     "  k.cam = c.sum();", "  k.cam = c(1);", ["compare_tests"]),
    ("error-without-correlation", "the mean's error without the autocorrelation time", "compare/src/analysis/statistics.cpp",
     "e.standard_error = std::sqrt(c0 * nd / (nd - 1.0) * 2.0 * e.tau_int / nd);",
     "e.standard_error = std::sqrt(c0 * nd / (nd - 1.0) / nd);", ["compare_tests"]),
    # The closed forms.
    ("eq1-coefficient", "Eq. (1) with 3a instead of 3a/2", "theory/include/addedmass/theory/closed_form.hpp",
     "return (quarter / a + three_halves * a * (1 + a)) - quarter;", "return (quarter / a + 2 * three_halves * a * (1 + a)) - quarter;",
     ["theory_tests"]),
    ("sphere-constant", "the sphere's -1/2 dropped to -1/4", "theory/include/addedmass/theory/closed_form.hpp",
     "return (eighth / a + three_halves * a * (1 + 2 * a * (1 + a))) - half;",
     "return (eighth / a + three_halves * a * (1 + 2 * a * (1 + a))) - half / 2;", ["theory_tests"]),
    # The readers.
    ("scene-unknown-key", "a scene's unknown key accepted", "model/src/scene.cpp",
     'if (!seen_.count(std::string(key.str()))) throw error(std::string(key.str()), "unknown key");',
     'if (!seen_.count(std::string(key.str()))) continue;', ["model_tests", "fuzz_regression_tests"]),
    ("force-record-malformed", "a malformed force-record line read as the end of the record", "model/src/records.cpp",
     'b.steps))\n      throw core::InvalidParameter(file.string(), "line " + std::to_string(number) + ": malformed");',
     "b.steps))\n      break;", ["model_tests", "compare_tests", "fuzz_regression_tests"]),
]

# Tests of minutes each that exercise no code the faults touch beyond what the others do.
SLOW = "TiledBed.*:Bed.APeriodicTiledBed*:Bed.ATiledDamped*"
TARGETS = ["theory_tests", "model_tests", "dem_tests", "compare_tests", "fuzz_regression_tests"]


def run(cmd, **kw):
    return subprocess.run(cmd, text=True, capture_output=True, **kw)


def copy_sources():
    """The working tree's files into SRC. A file whose bytes differ from the copy's is
    written anew (a fresh time stamp, so the build sees it changed); the others keep theirs,
    so an earlier build there is reused. Files the tree no longer has are removed."""
    files = [f for f in run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, check=True).stdout.split("\n")
             if f and not f.startswith("build/") and (ROOT / f).is_file()]
    wanted = set(files)
    if SRC.exists():
        for path in SRC.rglob("*"):
            if path.is_file() and str(path.relative_to(SRC)) not in wanted:
                path.unlink()
    for f in files:
        src, dst = ROOT / f, SRC / f
        data = src.read_bytes()
        if dst.is_file() and dst.read_bytes() == data:
            continue
        dst.parent.mkdir(parents=True, exist_ok=True)
        dst.write_bytes(data)
        shutil.copymode(src, dst)


def build(jobs):
    r = run(["cmake", "--build", str(BUILD), "-j", str(jobs), "--target", *TARGETS])
    return r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]


def first_failure(binaries, env):
    for b in binaries:
        r = run([str(BUILD / "tests" / b), "--gtest_fail_fast", f"--gtest_filter=-{SLOW}"], env=env, cwd=BUILD / "tests")
        if r.returncode != 0:
            for line in r.stdout.splitlines():
                if line.startswith("[  FAILED  ]"):
                    return f"{b}: {line.split()[3] if len(line.split()) > 3 else line}"
            return f"{b}: exit {r.returncode}"
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", default="")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    args = parser.parse_args()
    only = set(filter(None, args.only.split(",")))
    unknown = only - {m[0] for m in MUTANTS}
    if unknown:
        print(f"mutants: unknown fault {sorted(unknown)}", file=sys.stderr)
        return 2
    WORK.mkdir(parents=True, exist_ok=True)
    copy_sources()
    for name, _, path, original, planted, _ in MUTANTS:
        count = (SRC / path).read_text().count(original)
        if count != 1:
            print(f"mutants: {name}: its text stands {count} times in {path}, not once", file=sys.stderr)
            return 2
    configure = ["cmake", "-S", str(SRC), "-B", str(BUILD), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                 "-DADDEDMASS_BUILD_BENCHMARKS=OFF", "-DADDEDMASS_BUILD_PYTHON=OFF", "-DADDEDMASS_AVX2_FINGERPRINT=OFF"]
    if run(configure).returncode != 0:
        print("mutants: cmake configure failed", file=sys.stderr)
        return 1
    env = dict(os.environ, ADDEDMASS_SKIP_LAMMPS="1")
    ok, log = build(args.jobs)
    if not ok:
        print("mutants: the unmutated sources do not build\n" + log, file=sys.stderr)
        return 1
    binaries = sorted({b for m in MUTANTS for b in m[5]})
    failure = first_failure(binaries, env)
    if failure:
        print(f"mutants: the unmutated sources fail a test ({failure})", file=sys.stderr)
        return 1
    rows, missed = [], 0
    for name, what, path, original, planted, tests in MUTANTS:
        if only and name not in only:
            continue
        file = SRC / path
        text = file.read_text()
        file.write_text(text.replace(original, planted, 1))
        start = time.time()
        try:
            ok, log = build(args.jobs)
            caught = "does not build" if not ok else first_failure(tests, env)
        finally:
            file.write_text(text)
        missed += caught is None
        rows.append((name, what, path, caught or "NOT CAUGHT", time.time() - start))
        print(f"{name:28s} {caught or 'NOT CAUGHT'}  ({time.time() - start:.0f} s)", flush=True)
    build(args.jobs)  # leave the copy built as the sources are
    print("\n| fault | what is planted | where | caught by |\n|---|---|---|---|")
    for name, what, path, caught, _ in rows:
        print(f"| {name} | {what} | `{path}` | {caught} |")
    print(f"\n{len(rows) - missed} of {len(rows)} faults caught")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
