"""ftofc.design, Design, Design.from_json, ftofc.check: against the CLI and independent facts."""

import json

import numpy as np
import pytest

import ftofc
from conftest import SPECS, chain_spec

EXAMPLE1 = SPECS / "example1.toml"


def test_design_from_path_string_and_dict_agree():
    text = EXAMPLE1.read_text()
    a = ftofc.design(EXAMPLE1)
    b = ftofc.design(str(EXAMPLE1))
    c = ftofc.design(text)
    assert a.valid and b.valid and c.valid
    assert np.array_equal(a.L, c.L) and np.array_equal(a.a, c.a)
    d = ftofc.design(chain_spec(3))
    assert d.p == 3 and d.L.shape == (4,) and d.a.shape == (2,)


def test_gains_are_the_placed_polynomial():
    # poles -2, -3, -4: (s + 2)(s + 3)(s + 4) = s^3 + 9 s^2 + 26 s + 24, exactly.
    d = ftofc.design(EXAMPLE1)
    assert list(d.L) == [9.0, 26.0, 24.0]
    assert list(d.a) == [1.0]
    # bandwidth 2 at p = 3: (s + 2)^4
    assert list(ftofc.design(chain_spec(3)).L) == [8.0, 24.0, 32.0, 16.0]


def test_document_and_report_match_the_cli(cli, tmp_path):
    d = ftofc.design(EXAMPLE1)
    code, out, _ = cli("design", EXAMPLE1, "--json")
    assert code == 0
    assert d.document == json.loads(out)
    assert d.document["digest"].startswith("sha256:")
    code, out, _ = cli("design", EXAMPLE1)
    assert code == 0 and d.report() == out
    assert [c["name"] for c in d.checks] == [c["name"] for c in json.loads(cli("design", EXAMPLE1, "--json")[1])["checks"]]
    assert all(set(c) == {"name", "passed", "detail", "hint"} for c in d.checks)


def test_failing_design_is_reported_not_raised():
    d = ftofc.design(SPECS / "paper" / "example1-printed.toml")
    assert not d.valid
    failed = [c for c in d.checks if not c["passed"]]
    assert any(c["name"] == "Remark 4" for c in failed)
    with pytest.raises(ftofc.DesignError):
        ftofc.Controller(d)


def test_to_json_and_from_json_round_trip(tmp_path, cli):
    d = ftofc.design(EXAMPLE1)
    path = tmp_path / "gains.json"
    text = d.to_json(path)
    assert path.read_text() == text
    code, out, _ = cli("check", path)
    assert code == 0 and out.startswith("ok ")
    back = ftofc.Design.from_json(path)
    assert back.valid and np.array_equal(back.L, d.L) and back.document == d.document


def test_from_json_refuses_a_tampered_document(tmp_path):
    doc = ftofc.design(EXAMPLE1).document
    doc["controller"]["k2"] = 3.0
    path = tmp_path / "edited.json"
    path.write_text(json.dumps(doc, indent=2))
    with pytest.raises(ftofc.DesignError, match="disagrees with its re-derivation"):
        ftofc.Design.from_json(path)
    with pytest.raises(ftofc.SpecError):
        ftofc.Design.from_json(tmp_path / "missing.json")


def test_spec_errors_name_the_field():
    with pytest.raises(ftofc.SpecError) as e:
        ftofc.design(SPECS / "invalid" / "negative-T.toml")
    assert e.value.field == "controller.T" and "controller.T: must be > 0" in e.value.message
    spec = chain_spec(2)
    spec["observer"]["T"] = "five"
    with pytest.raises(ftofc.SpecError) as e:
        ftofc.design(spec)
    assert e.value.field == "observer.T" and "expected f64" in e.value.message
    spec["observer"]["T"] = None
    with pytest.raises(ftofc.SpecError) as e:
        ftofc.design(spec)
    assert e.value.field == "observer.T"
    with pytest.raises(ftofc.SpecError) as e:
        ftofc.design("not toml = [")
    assert e.value.field is None
    with pytest.raises(ftofc.SpecError) as e:
        ftofc.design(EXAMPLE1, search="fast")
    assert e.value.field == "search"
    with pytest.raises(TypeError):
        ftofc.design(42)


def test_numpy_values_are_accepted_in_a_dict():
    spec = chain_spec(2)
    spec["plant"]["x0"] = np.array([0.5, -0.25])
    spec["controller"]["k2"] = np.float64(1.0)
    spec["p"] = np.int64(2)
    assert np.array_equal(ftofc.design(spec).L, ftofc.design(chain_spec(2)).L)


def _cli_lines(out):
    """The CLI's check output: one (status, path) per entry line."""
    return [(line.split()[0], line.split()[1].rstrip(":")) for line in out.splitlines() if not line.startswith(" ")]


def test_check_agrees_with_the_cli(cli, tmp_path):
    d = ftofc.design(EXAMPLE1)
    d.to_json(tmp_path / "gains.json")
    for name in ["check-remark4.toml", "check-theta.toml", "negative-T.toml"]:
        (tmp_path / name).write_text((SPECS / "invalid" / name).read_text())
    (tmp_path / "example1.toml").write_text(EXAMPLE1.read_text())
    results = ftofc.check(tmp_path)
    code, out, _ = cli("check", tmp_path)
    assert code == 2
    assert [(r["status"], r["path"]) for r in results] == _cli_lines(out)
    by = {r["path"].rsplit("/", 1)[1]: r for r in results}
    assert by["gains.json"]["kind"] == "document" and by["gains.json"]["status"] == "ok"
    assert by["example1.toml"]["checks"] == len(d.checks)
    assert "Remark 4" in [c["name"] for c in by["check-remark4.toml"]["failed"]]
    assert by["negative-T.toml"]["error"]["field"] == "controller.T"
    assert by["negative-T.toml"]["error"]["message"] in out
    for c in by["check-theta.toml"]["failed"]:
        assert f"{c['name']}: {c['detail']}" in out
    (tmp_path / "empty").mkdir()
    with pytest.raises(ftofc.SpecError, match="no \\*.toml specs"):
        ftofc.check(tmp_path / "empty")
    missing = ftofc.check(tmp_path / "missing.toml")
    assert missing[0]["status"] == "ERROR" and "cannot read spec" in missing[0]["error"]["message"]
