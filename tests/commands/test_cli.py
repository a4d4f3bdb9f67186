"""The ironbird command and its modal-survey subcommand."""

import csv
import types

import pytest

from rig import cli


def test_modal_survey_writes_tables(tmp_path, capsys):
    assert cli.main(["modal-survey", "--config", "0", "--out", str(tmp_path), "--rerun", "off", "--plots", "off"]) == 0
    with (tmp_path / "modal_survey.csv").open() as fh:
        reader = csv.DictReader(fh)
        assert reader.fieldnames[:7] == ["config", "mode", "name", "frequency_hz", "damping_ratio", "measured_frequency_hz", "error_pct"]
        rows = list(reader)
    assert [r["name"] for r in rows][0] == "bending_1_sym" and len(rows) == 6
    assert "frequency (Hz)" in (tmp_path / "modal_survey.md").read_text()
    assert not list(tmp_path.glob("*.partial"))


def test_unknown_configuration_is_refused(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["modal-survey", "--config", "9", "--out", str(tmp_path)])
    assert exc.value.code == 2
    assert "unknown configuration 9" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_unknown_command(capsys):
    assert cli.main(["fly"]) == 2
    assert "unknown command 'fly'" in capsys.readouterr().err


def test_atomic_writer_leaves_nothing_on_failure_and_can_sync(tmp_path):
    from rig.io import atomic_path, atomic_write_text

    target = tmp_path / "out.txt"
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_text("half")
            raise RuntimeError("interrupted")
    assert list(tmp_path.iterdir()) == []  # neither the target nor the temporary name
    with atomic_path(target, create=False) as tmp:
        assert not tmp.exists()  # for writers that must create the file themselves
        tmp.write_text("made")
    assert target.read_text() == "made"
    atomic_write_text(target, "synced", fsync=True)
    assert target.read_text() == "synced" and [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def test_models_are_found_from_any_folder(tmp_path):
    # rig.paths: $IRONBIRD_MODELS first, then the checkout's models/, then the installed copy.
    import os
    import shutil
    import subprocess
    import sys

    from rig import paths

    assert paths.MODEL_DIR == paths.ROOT / "models" / "ironbird"  # a checkout uses its own
    mine = tmp_path / "my_models"
    shutil.copytree(paths.MODEL_DIR, mine / "ironbird")
    env = dict(os.environ, IRONBIRD_MODELS=str(mine))
    out = subprocess.run([sys.executable, "-c", "import rig.paths as p; print(p.DEFAULT_PARAMETERS)"], cwd=tmp_path,
                         env=env, capture_output=True, text=True, check=True).stdout.strip()
    assert out == str(mine / "ironbird" / "parameters.toml")
    res = subprocess.run([sys.executable, "-m", "rig.cli", "modal-survey", "--config", "0", "--out", "s", "--rerun", "off",
                          "--plots", "off"], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "s" / "modal_survey.csv").is_file()


def test_readme_python_example(capsys):
    # The README's "From Python" block, run as written.
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    block = text.split("## From Python", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    namespace: dict = {}
    exec(compile(block, "README.md", "exec"), namespace)
    assert namespace["closed"].status == "ok" and namespace["closed"].n == 2000
    assert namespace["closed"].metadata["controller"] == "LQGF"
    out = capsys.readouterr().out
    assert out.startswith("ok [")


def test_every_entry_point_resolves():
    import rig

    for name in rig.__all__:
        assert callable(getattr(rig, name)), name
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        rig.nope


def _run_with_fake_command(monkeypatch):
    seen = {}

    def fake_main(argv):
        import os
        seen.update({var: os.environ.get(var) for var in cli.BLAS_THREAD_VARS})
        return 0

    monkeypatch.setattr(cli.importlib, "import_module", lambda name: types.SimpleNamespace(main=fake_main))
    assert cli.main(["bench"]) == 0
    return seen


def test_the_command_runs_blas_on_one_thread_unless_told(monkeypatch):
    for var in cli.BLAS_THREAD_VARS:
        monkeypatch.delenv(var, raising=False)
    assert _run_with_fake_command(monkeypatch) == {var: "1" for var in cli.BLAS_THREAD_VARS}
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    assert _run_with_fake_command(monkeypatch)["OMP_NUM_THREADS"] == "2"
