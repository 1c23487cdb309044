#!/usr/bin/env python3
"""scripts/validation: the checks at their bounds, and the driver on two
stand-in cases whose runs are known (one fails): a failed case does not stop
the other, the command exits 1, a second run gives the same table, and
nothing it did not write is removed or overwritten."""
import contextlib
import io
import json
import pathlib
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "scripts" / "validation"))
import cases  # noqa: E402
import validate  # noqa: E402
from figures import at_least, at_most, between, within  # noqa: E402

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def test_checks():
    check(within("s", 34.65, 33, 0.05, "").passed, "within: 34.65 is within 5 % of 33")
    check(not within("s", 34.7, 33, 0.05, "").passed, "within: 34.7 is not within 5 % of 33")
    check(not within("s", None, 33, 0.05, "").passed, "within: no value fails")
    check("+5.0 %" in within("s", 34.65, 33, 0.05, "", unit="MPa").ours, "within: says how far it is")
    check(between("b", 0.7, 0.6, 0.7, "", "").passed and not between("b", 0.71, 0.6, 0.7, "", "").passed,
          "between: its bounds are inside")
    check(at_most("m", 1e-4, 1e-4, "", "").passed and not at_most("m", 1.1e-4, 1e-4, "", "").passed,
          "at_most: its limit is inside")
    check(at_least("l", 3, 3, "", "").passed and not at_least("l", 2, 3, "", "").passed,
          "at_least: its limit is inside")
    check(at_most("m", 213, 379.398, "", "", unit="mm", digits=0).tolerance == "<= 379 mm",
          "a limit is shown to the figure's digits")


def stand_in_cases():
    """Two cases: 'good' measures 33.0 against 33, 'bad' fails its run."""
    def measure(value):
        def m(out, quick):
            v = json.loads((out / "value.json").read_text())["value"]
            return [within("sigma", v, 33.0, 0.05, "a stand-in")], []
        return m
    return [cases.Case("good", "Good", "good", True, measure(33.0)),
            cases.Case("bad", "Bad", "bad", True, measure(None))]


def fake_run(case, out, quick, m):
    out.mkdir(parents=True)
    (out / "value.json").write_text(json.dumps({"value": 33.0 if case.slug == "good" else 40.0}))
    ok = case.slug == "good"
    (out / "run.json").write_text(json.dumps({"ok": ok, "seconds": 1.0, "machine": m}))
    return ok, 1.0


def run(out, *args):
    sys.argv = ["validate.py", "-o", str(out), *args]
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        try:
            code = validate.main()
        except SystemExit as e:
            code = e.code
    return code, text.getvalue()


def table_of(printed):
    """The printed table without its wall-time column."""
    lines = printed[printed.index("case "):].split("\n\n")[0].splitlines()
    return [line[:150] for line in lines]


def test_driver():
    validate.CASES[:] = stand_in_cases()
    validate.run_case = fake_run
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        users = root / "users"
        users.mkdir()
        (users / "mine.txt").write_text("a user's file")
        code, _ = run(users)
        check(code not in (0, None) and (users / "mine.txt").read_text() == "a user's file",
              "a folder holding files validate did not write is refused and left as it was")

        out = root / "validation"
        code, first = run(out)
        check(code == 1, f"a failed figure makes it exit 1 (got {code})")
        check("good" in first and "bad" in first, "a failed case does not stop the others")
        index = (out / "report" / "index.md").read_text()
        check("[good](good.md)" in index and "[bad](bad.md)" in index, "the report's index lists both cases")
        check("| pass |" in index and "| FAIL |" in index,
              "the report's table says pass and FAIL")
        (out / "good" / "left-by-the-first-run").write_text("")
        (out / "notes.txt").write_text("a user's note beside the results")
        code, second = run(out)
        check(not (out / "good" / "left-by-the-first-run").exists(), "a case reruns from a clean folder")
        check((out / "notes.txt").read_text() == "a user's note beside the results",
              "a file validate did not write is left alone")
        check(table_of(first) == table_of(second), "a second run gives the same table")
        (out / "good" / "value.json").write_text(json.dumps({"value": 40.0}))
        code, again = run(out, "--no-run", "--case", "good")
        check("FAIL" in again and code == 1, "--no-run measures the results again, without rerunning")


def test_publish_one_case():
    """A case published alone replaces its own rows only, and says so."""
    validate.CASES[:] = stand_in_cases()
    m = {"cpu": "a CPU", "cores": 2, "commit": "abc1234", "date": "2026-01-01 00:00 UTC"}
    result = lambda slug, v: {"slug": slug, "seconds": 60.0, "plots": [], "plot_paths": {},  # noqa: E731
                              "figures": [within("sigma", v, 33.0, 0.05, "a stand-in")]}
    with tempfile.TemporaryDirectory() as tmp:
        docs = pathlib.Path(tmp)
        validate.write_report(docs, [result("good", 33.0), result("bad", 40.0)], m, False, validate.CASES, docs)
        for _ in range(2):
            validate.write_report(docs, [result("bad", 33.1)], dict(m, commit="def5678"), False, validate.CASES,
                                  docs, merge_into=docs / "index.md")
        index = (docs / "index.md").read_text()
        check("[good](good.md)" in index and 0 < index.index("[good]") < index.index("[bad]"),
              "the case not rerun keeps its row, in the cases' order")
        check("| FAIL |" not in index and "40.0" not in index, "the rerun case's rows are replaced")
        check("Last run: full mode" in index and index.count("Rerun alone: bad; full mode") == 1
              and "commit def5678" in index, "the index says which case was rerun alone, once")


def main():
    test_checks()
    test_driver()
    test_publish_one_case()
    if failures:
        sys.exit("validation scripts:\n  " + "\n  ".join(failures))
    print("validation scripts: the checks hold at their bounds; the driver keeps going, exits 1, "
          "repeats its table and removes only what it wrote")


if __name__ == "__main__":
    main()
