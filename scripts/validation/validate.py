#!/usr/bin/env python3
"""Reruns the validation cases, checks each figure against its reference,
prints one table and writes the validation report.

    validate.py [--quick] [--case SLUG]... [-o DIR] [--publish] [--no-run] [--list]

Each case runs its example's run.sh (with --quick in the quick subset)
into DIR/<slug>/ (default results/validation), from a clean state: a
case's folder is removed first, but only when this command wrote it (the
stamp DIR/.validate lists what it wrote; anything else stops it). A case
that fails does not stop the others. The report goes to DIR/report/:
index.md with the table, one page per case, figures/. --publish writes the
same pages and figures into docs/validation/, where each page keeps its
hand-written part above the marker line; with --case, the published
index keeps the other cases' rows and says which were rerun alone. --no-run measures and reports
the results of the last run again without rerunning it (after a change of
a check). Exits 1 if any figure fails."""
import argparse
import datetime
import json
import os
import pathlib
import platform
import shutil
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from cases import CASES, measure  # noqa: E402
from figures import failed  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
STAMP = ".validate"
MARKER = "<!-- Below this line: written by scripts/validate.sh from its last run. Do not edit. -->"


def machine():
    info = {}
    for line in open("/proc/cpuinfo"):
        key, _, value = line.partition(":")
        info.setdefault(key.strip(), value.strip())
    cpu = info.get("model name") or platform.processor() or "unknown CPU"
    if "cpu family" in info:
        cpu += f" (family {info['cpu family']}, model {info.get('model', '?')})"
    commit = subprocess.run(["git", "-C", str(ROOT), "describe", "--always", "--dirty"],
                            capture_output=True, text=True).stdout.strip() or "unknown"
    return {"cpu": cpu, "cores": os.cpu_count(), "commit": commit,
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}


def load_stamp(out: pathlib.Path):
    p = out / STAMP
    return set(json.loads(p.read_text())["written"]) if p.is_file() else set()


def save_stamp(out: pathlib.Path, written):
    (out / STAMP).write_text(json.dumps({"written": sorted(written)}, indent=1) + "\n")


def clean(out: pathlib.Path, name: str, written):
    """Remove out/name for a fresh run, if this command wrote it."""
    target = out / name
    if target.exists():
        if name not in written:
            sys.exit(f"validate: {target} exists and was not written by validate: move it away or choose -o")
        shutil.rmtree(target)


def run_case(case, out: pathlib.Path, quick: bool, m):
    """Runs examples/<example>/run.sh into out; returns (ok, seconds)."""
    out.mkdir(parents=True)
    cmd = [str(ROOT / "examples" / case.example / "run.sh")] + (["--quick"] if quick else [])
    env = dict(os.environ, DEMIX_RESULTS=str(out))
    start = time.monotonic()
    with open(out / "log.txt", "w") as log:
        rc = subprocess.run(cmd, cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT).returncode
    seconds = time.monotonic() - start
    (out / "run.json").write_text(json.dumps({"ok": rc == 0, "seconds": seconds, "machine": m}) + "\n")
    return rc == 0, seconds


def last_run(out: pathlib.Path):
    """(ok, seconds, machine) of the run that wrote out, for --no-run."""
    r = json.loads((out / "run.json").read_text())
    return r["ok"], r["seconds"], r["machine"]


def figure_name(case, out: pathlib.Path, png: pathlib.Path):
    """A plot's name in the report: the case and the plot's path under its
    run, so that two runs' curves.png do not collide."""
    parts = list(png.relative_to(out).parts)
    if len(parts) > 1 and parts[0] == case.example:
        parts = parts[1:]
    return "-".join([case.slug] + parts)


def status(f):
    return {True: "pass", False: "FAIL", None: "shown"}[f.passed]


def table(results):
    lines = ["| case | figure | reference | ours | tolerance | result | wall time |", "|---|---|---|---|---|---|---|"]
    for r in results:
        for k, f in enumerate(r["figures"]):
            wall = f"{r['seconds'] / 60:.1f} min" if k == 0 else ""
            case = f"[{r['slug']}]({r['slug']}.md)" if k == 0 else ""
            lines.append(f"| {case} | {f.name} | {f.reference} | {f.ours} | {f.tolerance} | {status(f)} | {wall} |")
    return "\n".join(lines)


def print_table(results):
    """The table on a terminal: long texts cut to their column."""
    cols = [("case", 20), ("figure", 46), ("reference", 34), ("ours", 20), ("tolerance", 15), ("result", 6),
            ("wall", 8)]
    cut = lambda s, w: s if len(s) <= w else s[:w - 1] + "~"
    print(" ".join(f"{name:<{w}}" for name, w in cols))
    for r in results:
        for k, f in enumerate(r["figures"]):
            cells = [r["slug"] if k == 0 else "", f.name, f.reference, f.ours, f.tolerance, status(f),
                     f"{r['seconds'] / 60:.1f} min" if k == 0 else ""]
            print(" ".join(f"{cut(c, w):<{w}}" for c, (_, w) in zip(cells, cols)).rstrip())


def page(case, r, m, quick, prose, remeasured=None):
    """One case's page: its hand-written part, then the run's."""
    rerun = f"examples/{case.example}/run.sh" + (" --quick" if quick else "")
    lines = [prose.rstrip() + "\n" if prose else f"# {case.title}\n", MARKER, "",
             "## The last run", "",
             f"- mode: {'quick' if quick else 'full'}; date: {m['date']}; machine: {m['cpu']}, {m['cores']} cores; "
             f"commit {m['commit']}; wall time {r['seconds'] / 60:.1f} min"
             + (f"; measured again without rerunning by the checks of commit {remeasured}" if remeasured else ""),
             f"- rerun this case alone: `{rerun}` (writes under `results/`), or "
             f"`scripts/validate.sh --case {case.slug}{' --quick' if quick else ''}`", "",
             "| figure | reference | ours | tolerance | result | source |", "|---|---|---|---|---|---|"]
    for f in r["figures"]:
        lines.append(f"| {f.name} | {f.reference} | {f.ours} | {f.tolerance} | {status(f)} | {f.source} |")
    lines.append("")
    for png in r["plots"]:
        lines += [f"![{png}](figures/{png})", ""]
    return "\n".join(lines)


def hand_written(path: pathlib.Path):
    if not path.is_file():
        return ""
    text = path.read_text()
    return text.split(MARKER)[0]


def write_report(where: pathlib.Path, results, m, quick, cases, docs: pathlib.Path, remeasured=None,
                 merge_into=None):
    """index.md, a page per case and figures/ into where. With merge_into (a
    published index.md), the cases not rerun keep their rows there."""
    (where / "figures").mkdir(parents=True, exist_ok=True)
    by_slug = {c.slug: c for c in cases}
    for r in results:
        case = by_slug[r["slug"]]
        # figures/ is the report's own: a case's plots of an earlier run go.
        for old in (where / "figures").glob(f"{case.slug}-*.png"):
            old.unlink()
        for png in r["plots"]:
            shutil.copyfile(r["plot_paths"][png], where / "figures" / png)
        (where / f"{case.slug}.md").write_text(page(case, r, m, quick, hand_written(docs / f"{case.slug}.md"),
                                                    remeasured))
    head = hand_written(docs / "index.md") or "# Validation\n"
    n_fail = sum(f.passed is False for r in results for f in r["figures"])
    n_cases = f"{len(results)} case{'s' if len(results) != 1 else ''}"
    stamp = (f"{'quick' if quick else 'full'} mode, {m['date']}, {m['cpu']} ({m['cores']} cores), "
             f"commit {m['commit']}; {n_cases} in {sum(r['seconds'] for r in results) / 60:.0f} min, "
             f"{'every figure within its tolerance' if not n_fail else f'{n_fail} figures out of their tolerance'}"
             + (f" (measured again without rerunning, by the checks of commit {remeasured})." if remeasured else "."))
    stamps, rows = [f"Last run: {stamp}"], table(results)
    if merge_into is not None:
        stamps, kept = published_index(merge_into)
        rerun = f"Rerun alone: {', '.join(sorted(r['slug'] for r in results))};"
        stamps = [s for s in stamps if not s.startswith(rerun)] + [f"{rerun} {stamp}"]
        lines = rows.splitlines()
        ours = rows_by_case(lines)
        rows = "\n".join(lines[:2] + [line for c in CASES for line in ours.get(c.slug, kept.get(c.slug, []))])
    index = [head.rstrip() + "\n", MARKER, ""] + [x for s in stamps for x in (s, "")] + [rows, ""]
    (where / "index.md").write_text("\n".join(index))


def rows_by_case(lines):
    """A report table's rows by case: a case's first row names it ("| [slug](slug.md) | ..."), its
    further rows leave that cell empty."""
    rows, slug = {}, None
    for line in lines:
        if line.startswith("| ") and not line.startswith(("| case |", "|---")):
            cell = line.split("|")[1].strip()
            slug = cell[1:cell.index("]")] if cell.startswith("[") else slug
            rows.setdefault(slug, []).append(line)
    return rows


def published_index(path: pathlib.Path):
    """The generated part of a published index.md: its run lines, and its table's rows by case."""
    text = path.read_text() if path.is_file() else ""
    lines = (text.split(MARKER)[1] if MARKER in text else "").splitlines()
    return [x for x in lines if x.startswith(("Last run:", "Rerun alone:"))], rows_by_case(lines)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--quick", action="store_true", help="the quick subset, each case in its quick form")
    p.add_argument("--case", action="append", default=[], help="run only this case (repeatable)")
    p.add_argument("-o", "--out", default=str(ROOT / "results" / "validation"))
    p.add_argument("--publish", action="store_true", help="also write the report into docs/validation/")
    p.add_argument("--no-run", action="store_true", help="measure and report the last run's results again")
    p.add_argument("--list", action="store_true", help="list the cases and exit")
    a = p.parse_args()
    if a.list:
        for c in CASES:
            print(f"{c.slug:<22} examples/{c.example:<26} {'quick and full' if c.quick else 'full only'}")
        return 0
    unknown = [s for s in a.case if s not in {c.slug for c in CASES}]
    if unknown:
        p.error(f"unknown case {', '.join(unknown)}; the cases: {', '.join(c.slug for c in CASES)}")
    cases = [c for c in CASES if (c.slug in a.case if a.case else (c.quick or not a.quick))]
    out = pathlib.Path(a.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    written = load_stamp(out)
    if any(out.iterdir()) and not written:
        sys.exit(f"validate: {out} holds files validate did not write: move them away or choose -o")
    m = machine()
    docs = ROOT / "docs" / "validation"
    results = []
    for case in cases:
        if a.no_run:
            if case.slug not in written or not (out / case.slug / "run.json").is_file():
                continue
            ok, seconds, m = last_run(out / case.slug)
        else:
            clean(out, case.slug, written)
            written.add(case.slug)
            save_stamp(out, written)
            print(f"validate: {case.slug}: examples/{case.example}/run.sh{' --quick' if a.quick else ''} "
                  f"-> {out / case.slug}", flush=True)
            ok, seconds = run_case(case, out / case.slug, a.quick, m)
        print(f"validate: {case.slug}: {'ran' if ok else 'FAILED'} in {seconds / 60:.1f} min", flush=True)
        figs, plots = measure(case, out / case.slug, a.quick)
        if not ok:
            figs = [failed("its run", f"run.sh failed: see {out / case.slug / 'log.txt'}")] + figs
        names = {figure_name(case, out / case.slug, pl): pl for pl in plots}
        r = {"slug": case.slug, "seconds": seconds, "figures": figs, "plots": list(names), "plot_paths": names}
        results.append(r)
        for f in figs:
            why = f"; {f.source}" if f.passed is False else ""
            print(f"  {status(f):<5} {f.name}: {f.ours} (reference {f.reference}, {f.tolerance}{why})", flush=True)
    print()
    print_table(results)
    for name in ("report",):
        clean(out, name, written)
    written.add("report")
    save_stamp(out, written)
    remeasured = machine()["commit"] if a.no_run else None
    write_report(out / "report", results, m, a.quick, cases, docs, remeasured)
    (out / "report" / "results.json").write_text(json.dumps(
        {"machine": m, "quick": a.quick, "cases": [
            {"slug": r["slug"], "seconds": r["seconds"], "figures": [
                {k: getattr(f, k) for k in ("name", "ours", "reference", "tolerance", "source", "passed")}
                for f in r["figures"]]} for r in results]}, indent=1) + "\n")
    print(f"\nvalidate: the report is in {out / 'report'} (index.md)")
    if a.publish:
        subset = bool(a.case) and {c.slug for c in cases} != {c.slug for c in CASES if c.quick or not a.quick}
        write_report(docs, results, m, a.quick, cases, docs, remeasured,
                     merge_into=docs / "index.md" if subset else None)
        print(f"validate: published into {docs}")
    n_fail = sum(f.passed is False for r in results for f in r["figures"])
    n_cases = f"{len(results)} case{'s' if len(results) != 1 else ''}"
    print(f"validate: {n_cases}, {n_fail} figures failed" if n_fail else
          f"validate: {n_cases}, every checked figure within its tolerance")
    return 1 if n_fail else 0


if __name__ == "__main__":
    sys.exit(main())
