"""The campaign file: the shipped default, one-line located errors, output-folder rules, keys."""

from __future__ import annotations

from pathlib import Path

import pytest

from wbc.campaign.cli_compare import MARKER_FILE, output_folder
from wbc.campaign.spec import build_spec
from wbc.campaign.store import ResultStore
from wbc.cli import main
from wbc.config.balance import BalanceParams, StepLimits
from wbc.config.campaign import StrategyEntry, load_campaign
from wbc.exceptions import ConfigError

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = ROOT / "tasks" / "campaigns" / "default.yaml"


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "campaign.yaml"
    path.write_text(text)
    return path


def test_default_campaign_compares_the_three_strategies_on_exo12() -> None:
    campaign = load_campaign(DEFAULT)
    assert [e.label for e in campaign.strategies] == [
        "alpha_split",
        "wrench_qp/daqp",
        "wbc_qp/daqp",
    ]
    assert campaign.robot == "exo12" and campaign.directions == 16
    assert campaign.bisection.tolerance == 0.05
    for entry in campaign.strategies:
        assert (
            campaign.preset_path(entry).resolve() == ROOT / "tasks" / f"exo12_{entry.strategy}.yaml"
        )
    assert len(campaign.conditions()) == 1


def test_no_observer_campaign_replaces_only_the_layer_keys_it_spells_out() -> None:
    """tasks/campaigns/no_observer.yaml: each run's controller is its preset's, with
    ``icp.disturbance: none`` (the presets' is ``observed``) and every other layer parameter
    the preset's."""
    campaign = load_campaign(ROOT / "tasks" / "campaigns" / "no_observer.yaml")
    assert [e.label for e in campaign.strategies] == [
        "alpha_split+disturbance=none",
        "wrench_qp/daqp+disturbance=none",
        "wbc_qp/daqp+disturbance=none",
    ]
    default = load_campaign(DEFAULT)
    condition = campaign.conditions()[0]
    for entry, plain in zip(campaign.strategies, default.strategies, strict=True):
        icp = build_spec(campaign, entry, condition, 3, 30.0).scenario["controller"]["icp"]
        base = build_spec(default, plain, condition, 3, 30.0).scenario["controller"]["icp"]
        assert icp["disturbance"] == "none" and base["disturbance"] == "observed"
        assert {k: v for k, v in icp.items() if k != "disturbance"} == {
            k: v for k, v in base.items() if k != "disturbance"
        }
        assert base["t_s"] == 0.35  # the preset's value, not BalanceParams' default (1 s)


def test_stepping_campaign_compares_the_wbc_qp_preset_with_the_papers_step() -> None:
    """tasks/campaigns/stepping.yaml: exo12's wbc_qp preset as it is (the ICP adaptation and
    the capture placement) and with ``stepping: {adaptation: none, placement: clip}``, which
    replaces those two keys only: every other stepping key and the whole layer stay the
    preset's."""
    campaign = load_campaign(ROOT / "tasks" / "campaigns" / "stepping.yaml")
    assert [e.label for e in campaign.strategies] == [
        "wbc_qp/daqp",
        "wbc_qp/daqp+stepping.adaptation=none+stepping.placement=clip",
    ]
    condition = campaign.conditions()[0]
    preset, paper = (
        build_spec(campaign, entry, condition, 3, 30.0).scenario["controller"]
        for entry in campaign.strategies
    )
    assert (preset["stepping"]["adaptation"], preset["stepping"]["placement"]) == (
        "icp",
        "capture",
    )
    assert (paper["stepping"]["adaptation"], paper["stepping"]["placement"]) == ("none", "clip")
    assert paper["stepping"]["swing_duration"] == 0.3  # the preset's, not the default 0.35
    changed = {"adaptation", "placement"}
    assert {k: v for k, v in paper["stepping"].items() if k not in changed} == {
        k: v for k, v in preset["stepping"].items() if k not in changed
    }
    assert paper["icp"] == preset["icp"]


def test_entries_that_differ_by_preset_file_have_distinct_labels(tmp_path: Path) -> None:
    """Two entries of one strategy and solver, each from its own preset file, are two
    controllers: the label names the file, and each entry runs its own preset."""
    text = (ROOT / "tasks" / "exo12_wbc_qp.yaml").read_text()
    for name in ("exo12_wbc_qp.yaml", "tuned.yaml"):
        (tmp_path / name).write_text(text)
    path = _write(
        tmp_path,
        "name: presets\nrobot: exo12\nstrategies:\n  - {strategy: wbc_qp, solver: daqp}\n"
        "  - {strategy: wbc_qp, solver: daqp, preset: tuned.yaml}\n",
    )
    campaign = load_campaign(path)
    assert [e.label for e in campaign.strategies] == ["wbc_qp/daqp", "wbc_qp/daqp@tuned.yaml"]
    assert [campaign.preset_path(e).name for e in campaign.strategies] == [
        "exo12_wbc_qp.yaml",
        "tuned.yaml",
    ]


def test_icp_override_replaces_nested_keys_one_by_one() -> None:
    """``icp: {step_limits: {max_forward: 0.5}}`` replaces that one box limit; the preset's
    other limits (its own max_backward) and layer keys stay."""
    entry = StrategyEntry.model_validate(
        {"strategy": "wbc_qp", "icp": {"step_limits": {"max_forward": 0.5}, "k_icp": 50.0}}
    )
    assert entry.label == "wbc_qp+k_icp=50.0+step_limits.max_forward=0.5"
    preset = BalanceParams(t_s=0.35, step_limits=StepLimits(max_backward=0.2, max_width=0.3))
    merged = entry.apply_icp(preset)
    assert merged.step_limits == StepLimits(max_forward=0.5, max_backward=0.2, max_width=0.3)
    assert (merged.k_icp, merged.t_s) == (50.0, 0.35)
    assert merged.model_dump() == {
        **preset.model_dump(),
        "k_icp": 50.0,
        "step_limits": {**preset.step_limits.model_dump(), "max_forward": 0.5},
    }


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        (
            "strategies:\n  - {strategy: alpha_splitt}\n",
            ":2: strategies[0].strategy:",
            "'alpha_splitt' is not a valid strategy; allowed: alpha_split, wrench_qp, wbc_qp",
        ),
        (
            "strategies:\n  - {strategy: alpha_split, solver: daqp}\n",
            ":2: strategies[0].solver:",
            "strategy alpha_split solves no QP; strategies with a solver: wrench_qp, wbc_qp",
        ),
        (
            "strategies:\n  - {strategy: wbc_qp}\nbisection:\n  tolerence: 0.1\n",
            ":4: bisection.tolerence: unknown key; allowed keys: tolerance, upper, max_runs",
            "",
        ),
        (
            "strategies:\n  - {strategy: wbc_qp}\naxes:\n  friction: [0.5, -1]\n",
            ":4: axes.friction[1]:",
            "expected a number > 0, got -1",
        ),
        (
            "strategies:\n  - {strategy: wbc_qp}\naxes:\n  delay: [2]\n",
            ":4: axes.delay[0]:",
            "2 is not a valid delay",
        ),
        (
            "strategies:\n  - {strategy: wbc_qp}\naxes:\n  push_timing: [quiet, steps]\n",
            ":4: axes.push_timing[1]:",
            "allowed: quiet, correction, step",
        ),
        (
            "strategies:\n  - {strategy: wbc_qp}\ntiming:\n  step: 0\n",
            ":4: timing.step:",
            "expected a number > 0, got 0",
        ),
        (
            "strategies:\n  - {strategy: wbc_qp}\nsweep:\n  step: 0.2\n  upper: 0.1\n",
            ":5: sweep.upper:",
            "upper 0.1 is below step 0.2",
        ),
        (
            "strategies:\n  - {strategy: wbc_qp, icp: {disturbance: on}}\n",
            ":2: strategies[0].icp.disturbance:",
            "allowed: none, observed",
        ),
        (
            "strategies:\n  - {strategy: wbc_qp, stepping: {placement: deepest}}\n",
            ":2: strategies[0].stepping.placement:",
            "allowed: clip, capture",
        ),
        (
            "strategies:\n  - {strategy: wbc_qp}\nsearch: bisect\n",
            ":3: search:",
            "allowed: bisection, sweep",
        ),
    ],
)
def test_bad_campaign_is_one_located_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, where: str, message: str
) -> None:
    path = _write(tmp_path, text)
    assert main(["compare", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith(f"wbc: error: {path}{where}")
    assert message in err
    assert not (tmp_path / "out").exists()


def test_non_empty_foreign_folder_is_refused_own_folder_resumes(tmp_path: Path) -> None:
    campaign = load_campaign(DEFAULT)
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("someone else's")
    with pytest.raises(ConfigError, match="not empty and not the results of campaign"):
        output_folder(campaign, str(foreign))
    own = tmp_path / "own"
    own.mkdir()
    (own / MARKER_FILE).write_text('{"campaign": "default"}')
    assert output_folder(campaign, str(own)) == own
    assert output_folder(campaign, str(tmp_path / "new")) == tmp_path / "new"


def test_changed_configuration_gets_new_keys_and_no_old_result(tmp_path: Path) -> None:
    campaign = load_campaign(DEFAULT)
    entry, nominal = campaign.strategies[2], campaign.condition
    spec = build_spec(campaign, entry, nominal, 3, 40.0)
    store = ResultStore(tmp_path)
    store.add(spec, {"stood": True})
    assert ResultStore(tmp_path).get(spec) == {"stood": True}  # read back from the file
    changed = [
        build_spec(campaign, entry, nominal, 3, 40.0 * 1.0001),
        build_spec(campaign, entry, nominal, 4, 40.0),
        build_spec(campaign.model_copy(update={"recovery": 2.5}), entry, nominal, 3, 40.0),
        build_spec(campaign, entry, nominal.model_copy(update={"friction": 0.3}), 3, 40.0),
        build_spec(campaign, campaign.strategies[1], nominal, 3, 40.0),
        build_spec(campaign, entry.model_copy(update={"solver": "proxqp"}), nominal, 3, 40.0),
    ]
    assert len({spec.key, *(c.key for c in changed)}) == 1 + len(changed)
    assert all(ResultStore(tmp_path).get(c) is None for c in changed)
    assert build_spec(campaign, entry, nominal, 3, 40.0).key == spec.key  # reproducible


def test_com_push_campaign_is_the_default_pushed_at_the_com_height() -> None:
    """tasks/campaigns/com_push.yaml: the default campaign with the push's point moved from the
    phantom's centre to the COM's height (no moment about the COM), checked on the settled
    stance: MuJoCo's phantom body against Pinocchio's COM, within 1 cm."""
    import mujoco

    from wbc.sim.runner import prepare_run

    campaign = load_campaign(ROOT / "tasks" / "campaigns" / "com_push.yaml")
    default = load_campaign(DEFAULT)
    assert campaign.model_dump(exclude={"name", "push", "source"}) == default.model_dump(
        exclude={"name", "push", "source"}
    )
    assert campaign.push.model_dump(exclude={"point"}) == default.push.model_dump(exclude={"point"})
    assert default.push.point == (0.0, 0.0, 0.0) and campaign.push.point[:2] == (0.0, 0.0)
    spec = build_spec(campaign, campaign.strategies[0], campaign.conditions()[0], 0, 10.0)
    prepared = prepare_run(spec.scenario_record())
    plant = prepared.plant
    body = mujoco.mj_name2id(plant.model, mujoco.mjtObj.mjOBJ_BODY, campaign.push.body)
    point_world = plant.data.xpos[body] + plant.data.xmat[body].reshape(3, 3) @ campaign.push.point
    assert abs(point_world[2] - prepared.model.com[2]) < 0.01


@pytest.mark.parametrize(
    "path", sorted((ROOT / "tasks" / "campaigns").glob("*.yaml")), ids=lambda p: p.name
)
def test_shipped_campaigns_load_and_name_existing_presets(path: Path) -> None:
    """Every shipped campaign file validates, and each entry's preset is a file of the
    campaign's robot."""
    campaign = load_campaign(path)
    for entry in campaign.strategies:
        preset = campaign.preset_path(entry)
        assert preset.is_file(), preset
        assert (
            build_spec(campaign, entry, campaign.conditions()[0], 0, 10.0).scenario["robot"]
            == campaign.robot
        )
