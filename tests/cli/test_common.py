"""The live window's options, shared by `drive` and `robot --teach`: checked once, alike."""

from __future__ import annotations

from pathlib import Path

import pytest

from huntgather.cli.common import teaching_options
from huntgather.live.controls import default_bindings

BAD = {
    "unknown-rule": (dict(rule="widrow-hof"), "--rule: unknown rule 'widrow-hof' (did you mean"),
    "unknown-mode": (dict(mode="drive"), "--mode: unknown mode 'drive'"),
    "zero-eta": (dict(eta=0.0), "--eta: expected a finite number > 0 and <= 1000, got 0"),
    "nan-eta": (dict(eta=float("nan")), "--eta: expected a finite number > 0 and <= 1000, got nan"),
    "both-record-options": (
        dict(record=Path("x.jsonl"), no_record=True),
        "give --record FILE or --no-record, not both",
    ),
}


def _options(**given):
    args = dict(rule="widrow-hoff", mode="teach", eta=None, record=None, no_record=False)
    args["bindings"] = None
    args.update(given)
    return teaching_options(**args)


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_options_name_the_option(case) -> None:
    given, message = BAD[case]
    with pytest.raises(ValueError) as caught:
        _options(**given)
    assert str(caught.value).startswith(message)


def test_defaults_are_the_rules_eta_a_new_recording_here_and_the_default_keys(
    tmp_path, monkeypatch
) -> None:
    monkeypatch.chdir(tmp_path)
    for rule, eta in (("widrow-hoff", 0.01), ("perceptron", 0.5)):
        got = _options(rule=rule)
        assert (got.rule, got.mode, got.eta) == (rule, "teach", eta)
        assert got.record.parent == tmp_path and got.record.name.startswith("teaching-")
        assert not got.record.exists()
        assert got.keys == default_bindings()
    assert _options(eta=0.2, mode="watch")[1:3] == ("watch", 0.2)
    assert _options(no_record=True).record is None


def test_an_existing_recording_is_refused_and_kept(tmp_path) -> None:
    record = tmp_path / "old.jsonl"
    record.write_text("precious\n")
    with pytest.raises(ValueError, match="already exists; refusing to overwrite"):
        _options(record=record)
    assert record.read_text() == "precious\n"
    assert _options(record=tmp_path / "new.jsonl").record == tmp_path / "new.jsonl"


def test_bindings_are_loaded_over_the_defaults(tmp_path) -> None:
    path = tmp_path / "keys.yaml"
    path.write_text("drive: {k: forward}\n")
    keys = _options(bindings=path, no_record=True).keys
    assert keys.drive["k"] == "forward"
    assert keys.mode == default_bindings().mode
