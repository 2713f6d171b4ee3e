"""postprocess.run_info: the one reader of the run_info.json the decks write; bad records are named."""

import json

import pytest

from postprocess.run_info import beside, read_run_info, run_info_dt


def test_a_record_is_read_from_its_file_or_its_folder(tmp_path):
    (tmp_path / "run_info.json").write_text(json.dumps(dict(schema=1, dt=1e-5, model="addon")))
    assert (
        read_run_info(tmp_path) == read_run_info(tmp_path / "run_info.json") == dict(schema=1, dt=1e-5, model="addon")
    )
    assert run_info_dt(tmp_path) == 1e-5
    (tmp_path / "dumps").mkdir()
    assert beside([tmp_path / "dump.1.txt", tmp_path / "dumps" / "dump.2.txt"]) == {
        tmp_path / "run_info.json": read_run_info(tmp_path),
        tmp_path / "dumps" / "run_info.json": None,
    }


@pytest.mark.parametrize(
    "text, message",
    [
        (None, "run_info.json: no such file"),
        ("dt 1e-5\n", "run_info.json: not JSON"),
        ("[1, 2]", "run_info.json: expected a JSON object"),
        ('{"schema": 2, "dt": 1e-5}', "run_info.json: schema 2, this reader knows 1"),
        ('{"schema": 1}', "run_info.json: no 'dt'"),
        ('{"schema": 1, "dt": 0}', "run_info.json: dt must be a positive number, got 0"),
        ('{"schema": 1, "dt": true}', "run_info.json: dt must be a positive number, got True"),
    ],
)
def test_a_bad_record_is_refused_by_name(tmp_path, text, message):
    if text is not None:
        (tmp_path / "run_info.json").write_text(text)
    with pytest.raises(ValueError, match=message):
        run_info_dt(tmp_path / "run_info.json")
