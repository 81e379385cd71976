import pytest

from robustarms.eval.cli import main


def test_rollout_prints_tracking_error(capsys):
    assert main(["rollout", "--env", "robustarms/UArmII-AAA-v0", "--env-kwarg", "disturbance=none",
                 "--env-kwarg", "load=0.0"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "rms_error_deg" in out[1]
    rms, max_err, final = map(float, out[2].split()[2:5])
    assert 0 < rms < max_err < 0.05 and final < 0.01


def test_rollout_rejects_bad_input(capsys):
    assert main(["rollout", "--env", "robustarms/UArmII-XYZ-v0"]) == 2
    assert "valid: robustarms/UArmII-AAA-v0" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["rollout", "--episodes", "0"])
    with pytest.raises(SystemExit):
        main(["rollout", "--policy", "magic"])
