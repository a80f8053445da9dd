"""Sources that cannot be skipped: a key without a source entry, a source that says UNSOURCED
and a default the reader filled in are all listed (analytic.bridge.sources)."""

from pathlib import Path

import pytest

import sdesim
from analytic import ParameterError, read_bridge, read_bridge_file
from analytic.bridge.sources import (
    NO_ENTRY,
    SourceLog,
    Table,
    in_table_order,
    is_placeholder,
    is_unsourced,
)

EXAMPLES = Path(sdesim.__file__).parent / "examples"

# a one-mode file in which every input the reader uses has a source entry
SOURCED = """
name = "test"
g_m_per_s2 = 9.81
[deck]
span_m = 100.0
width_m = 4.0
mass_kg_per_m = 2000.0
rotary_inertia_kg_m2_per_m = 2667.0
lateral_frequency_hz = 0.5
damping_ratio = 0.007
modal_mass_kg = 100000.0
[cables]
inclination_deg = 60.0
[crowd]
pedestrians = 100
pedestrian_mass_kg = 70.0
alpha = 0.04
lambda = 0.3
step_frequency_hz = 1.0
pedestrian_k_n_s_m = 300.0
walker_model = "constant-k"
[walkers]
mass_kg = 76.9
mass_sd_kg = 10.0
pendulum_length_m = 1.17
pendulum_length_sd_m = 0.092
gait_frequency_hz = 0.9
gait_frequency_sd_hz = 0.065
margin_m = 0.0157
margin_sd_m = 0.002
absolute_share = 0.0
[analysis]
gammas = [0.5]
[response]
sync_amplitude_mm = 10.0
[sources]
"""
KEYS = [
    "g_m_per_s2",
    "deck.span_m",
    "deck.width_m",
    "deck.mass_kg_per_m",
    "deck.rotary_inertia_kg_m2_per_m",
    "deck.lateral_frequency_hz",
    "deck.damping_ratio",
    "deck.modal_mass_kg",
    "cables.inclination_deg",
    "crowd.pedestrians",
    "crowd.pedestrian_mass_kg",
    "crowd.alpha",
    "crowd.lambda",
    "crowd.step_frequency_hz",
    "crowd.pedestrian_k_n_s_m",
    "crowd.walker_model",
    *(
        f"walkers.{k}"
        for k in (
            "mass_kg",
            "mass_sd_kg",
            "pendulum_length_m",
            "pendulum_length_sd_m",
            "gait_frequency_hz",
            "gait_frequency_sd_hz",
            "margin_m",
            "margin_sd_m",
            "absolute_share",
        )
    ),
    "analysis.gammas",
    "response.sync_amplitude_mm",
]


def _file(tmp_path, text):
    f = tmp_path / "b.toml"
    f.write_text(text)
    return f


def _all_sourced(skip=()):
    return SOURCED + "".join(f'"{k}" = "a measurement"\n' for k in KEYS if k not in skip)


def test_a_fully_sourced_file_lists_nothing(tmp_path):
    f = read_bridge_file(_file(tmp_path, _all_sourced()))
    assert f.unsourced == ()
    assert set(f.sources) == set(KEYS)


def test_a_key_without_a_source_entry_is_listed(tmp_path):
    f = read_bridge_file(_file(tmp_path, _all_sourced(skip=["crowd.alpha"])))
    assert f.unsourced == ("crowd.alpha",)
    assert f.sources["crowd.alpha"] == NO_ENTRY
    assert read_bridge(_file(tmp_path, _all_sourced(skip=["crowd.alpha"]))).unsourced == (
        "crowd.alpha",
    )


def test_a_source_that_says_unsourced_is_listed(tmp_path):
    text = _all_sourced().replace(
        '"crowd.lambda" = "a measurement"', '"crowd.lambda" = "unsourced"'
    )
    assert read_bridge_file(_file(tmp_path, text)).unsourced == ("crowd.lambda",)


@pytest.mark.parametrize(
    "line,key",
    [
        ("pedestrian_k_n_s_m = 300.0\n", "crowd.pedestrian_k_n_s_m"),
        ("pedestrian_mass_kg = 70.0\n", "crowd.pedestrian_mass_kg"),
        ("gammas = [0.5]\n", "analysis.gammas"),
        ("modal_mass_kg = 100000.0\n", "deck.modal_mass_kg"),
        ("rotary_inertia_kg_m2_per_m = 2667.0\n", "deck.rotary_inertia_kg_m2_per_m"),
        ("sync_amplitude_mm = 10.0\n", "response.sync_amplitude_mm"),
        ("g_m_per_s2 = 9.81\n", "g_m_per_s2"),
        ('walker_model = "constant-k"\n', "crowd.walker_model"),
        ("absolute_share = 0.0\n", "walkers.absolute_share"),
        ("gait_frequency_sd_hz = 0.065\n", "walkers.gait_frequency_sd_hz"),
    ],
)
def test_a_default_the_reader_fills_in_is_listed_even_with_a_source_entry(tmp_path, line, key):
    text = _all_sourced().replace(line, "", 1)  # the source entry stays: the value is a default
    f = read_bridge_file(_file(tmp_path, text))
    assert f.unsourced == (key,)
    assert "the reader's default" in f.sources[key]


def test_k_300_is_listed_when_a_file_omits_it():
    # millennium_central.toml gives no pedestrian_k_n_s_m: the reader's 300 N s/m is a default
    b = read_bridge(EXAMPLES / "millennium_central.toml")
    assert b.pedestrian_k == 300.0 and "crowd.pedestrian_k_n_s_m" in b.unsourced


def test_the_example_files_list_every_estimate():
    central = read_bridge_file(EXAMPLES / "millennium_central.toml").unsourced
    # the six values once marked UNSOURCED only in comments, the step frequency (a choice)
    for key in (
        "deck.mass_kg_per_m",
        "deck.rotary_inertia_kg_m2_per_m",
        "deck.damping_ratio",
        "cables.inclination_deg",
        "crowd.pedestrian_mass_kg",
        "crowd.lambda",
        "crowd.step_frequency_hz",
        "response.sync_amplitude_mm",
    ):
        assert key in central, key
    modes = read_bridge_file(EXAMPLES / "millennium.toml").unsourced
    sync = ["G_n", "C_per_m_s", "alpha_rad", "sigma_rad_s", "gamma", "mean_rad_s"]
    for key in (
        "modes[3].pedestrians",
        "modes[0].step_frequency_hz",
        *(f"synchrony.{k}" for k in sync),
        "response.sync_amplitude_mm",
        "crowd.step_frequency_hz",
    ):
        assert key in modes, key
    # and what is sourced stays sourced
    assert "modes[0].span_m" not in modes and "crowd.alpha" not in modes


def test_a_mode_lists_only_its_own_keys():
    north, centre = (
        read_bridge(EXAMPLES / "millennium.toml", m) for m in ("north span L1", "centre span L1")
    )
    assert "modes[0].step_frequency_hz" in north.unsourced
    assert not any(k.startswith("modes[0]") for k in centre.unsourced)
    # the centre span's crowd is the file's (its entry has none of its own)
    assert "crowd.pedestrians" in centre.sources and "crowd.pedestrians" not in north.sources


def test_is_unsourced_and_the_table_order():
    assert is_unsourced("  unsourced: a guess") and not is_unsourced("Dallard et al. 2001")
    order = in_table_order({"response.x": "", "deck.a": "", "modes[1].b": "", "crowd.c": ""})
    assert list(order) == ["deck.a", "crowd.c", "modes[1].b", "response.x"]
    log = SourceLog({"t.a": "src"})
    t = Table({"a": 1}, "t", log)
    assert t.need("a") == 1 and t.get("b", 2, "why") == 2 and t.setting("c", 3) == 3
    assert log.sources() == {
        "t.a": "src",
        "t.b": "UNSOURCED: not in the file; the reader's default 2 (why)",
    }


@pytest.mark.parametrize(
    "entry",
    ['""', '"   "', '"-"', '"--"', '"?"', '"0"', "0", "1.5", "false", "true", "1979-05-27"]
    + ['"TBD"', '"n/a"', '"None"', '"todo."', '["Dallard et al. 2001"]', "[]"],
)
def test_a_blank_or_placeholder_source_is_unsourced(tmp_path, entry):
    text = _all_sourced().replace('"crowd.alpha" = "a measurement"', f'"crowd.alpha" = {entry}')
    f = read_bridge_file(_file(tmp_path, text))
    assert f.unsourced == ("crowd.alpha",)
    assert f.sources["crowd.alpha"].startswith("UNSOURCED: the source entry ")
    assert "is a placeholder" in f.sources["crowd.alpha"] and f.stale_sources == ()


@pytest.mark.parametrize(
    "entry", ["Arup", "ref. [7]", "Dallard et al. 2001", "N/A-rated test, Arup 2000", "Zürich"]
)
def test_a_short_real_source_stays_a_source(tmp_path, entry):
    text = _all_sourced().replace('"crowd.alpha" = "a measurement"', f'"crowd.alpha" = "{entry}"')
    f = read_bridge_file(_file(tmp_path, text))
    assert f.unsourced == () and f.sources["crowd.alpha"] == entry


def test_is_placeholder():
    for entry in ("", " \t ", "-", "—", "0", "2001", "?!", None, 0, 0.0, False, True, [], {}):
        assert is_placeholder(entry) and is_unsourced(entry), repr(entry)
    for entry in ("TBD", "tbd.", "(n/a)", "unknown", "FALSE", "none"):
        assert is_placeholder(entry), entry
    for entry in ("Arup", "UNSOURCED: a guess", "Strogatz et al. 2005", "k ~ 300 N s/m"):
        assert not is_placeholder(entry), entry
    assert is_unsourced("UNSOURCED: a guess") and not is_unsourced("Arup")


def test_a_placeholder_in_a_modes_sources_is_unsourced_on_that_mode(tmp_path):
    text = (EXAMPLES / "millennium.toml").read_text()
    old = 'span_m = "Arup (Ingenia'
    assert text.count(old) == 4
    f = _file(tmp_path, text.replace(old, 'span_m = "-" # "Arup (Ingenia', 1))
    bf = read_bridge_file(f)
    assert "modes[0].span_m" in bf.unsourced and "modes[1].span_m" not in bf.unsourced
    assert "modes[0].span_m" in bf.modes[0].unsourced


def test_a_source_entry_for_a_key_the_file_does_not_give_is_stale(tmp_path):
    # a typo of a key: the entry describes nothing; the key itself stays sourced
    text = _all_sourced() + '"crowd.alpah" = "a measurement"\n"deck.spam_m" = "x"\n'
    f = read_bridge_file(_file(tmp_path, text))
    assert f.stale_sources == ("deck.spam_m", "crowd.alpah") and f.unsourced == ()
    # a value removed, its entry kept: the default is unsourced and the entry stale
    text = _all_sourced().replace("pedestrian_k_n_s_m = 300.0\n", "", 1)
    f = read_bridge_file(_file(tmp_path, text))
    assert f.stale_sources == ("crowd.pedestrian_k_n_s_m",)
    assert f.unsourced == ("crowd.pedestrian_k_n_s_m",)
    # a table is not a key; a run setting the file gives is (its entry is not stale)
    text = _all_sourced() + '"deck" = "the deck"\n"response.paths" = "a choice"\n'
    text = text.replace("[response]\n", "[response]\npaths = 64\n")
    assert read_bridge_file(_file(tmp_path, text)).stale_sources == ("deck",)


def test_a_fully_sourced_file_and_the_examples_have_no_stale_entries(tmp_path):
    assert read_bridge_file(_file(tmp_path, _all_sourced())).stale_sources == ()
    for f in [*EXAMPLES.glob("*.toml"), *EXAMPLES.glob("bridges/*.toml")]:
        assert read_bridge_file(f).stale_sources == (), f


def test_a_modes_stale_entry_is_named_with_its_mode(tmp_path):
    text = (EXAMPLES / "millennium.toml").read_text()
    old = "[modes.sources]\n"
    f = _file(tmp_path, text.replace(old, old + 'onset_stable_pedestrians = "Arup"\n', 2))
    assert read_bridge_file(f).stale_sources == (
        "modes[0].onset_stable_pedestrians",
        "modes[1].onset_stable_pedestrians",
    )


def test_unquoted_dotted_source_keys_are_read_under_their_full_key(tmp_path):
    # [sources] deck.width_m = "..." is a sub-table in TOML: its entry is deck.width_m's
    text = _all_sourced().replace('"deck.width_m" = "a measurement"', 'deck.width_m = "Arup"')
    f = read_bridge_file(_file(tmp_path, text))
    assert f.sources["deck.width_m"] == "Arup" and f.unsourced == () and f.stale_sources == ()
    text = _all_sourced().replace('"deck.width_m" = "a measurement"', 'deck.width_n = "Arup"')
    f = read_bridge_file(_file(tmp_path, text))
    assert f.unsourced == ("deck.width_m",) and f.stale_sources == ("deck.width_n",)


def test_sources_that_are_not_a_table_name_the_table(tmp_path):
    text = 'sources = "Arup"\n' + SOURCED.replace("[sources]\n", "")
    with pytest.raises(ParameterError, match=r"\[sources\] in the bridge file must be a table"):
        read_bridge_file(_file(tmp_path, text))
