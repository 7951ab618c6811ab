"""Decision-list files: one list for all agents, sections per agent, errors that point."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.controllers import DecisionListSyntaxError, parse_decision_list
from mairl.controllers.list_files import parse_list_file, read_list_file
from mairl.errors import ValidationError

FOUR = {"S1": 4, "S2": 4, "S3": 4, "S4": 4}


def test_one_list_without_headers_serves_every_agent():
    lists = parse_list_file("# a comment\nif c1=H then 1 # serve the highway\nelse 2\n", FOUR)
    want = parse_decision_list("if c1=H then 1; else 2")
    assert set(lists) == set(FOUR) and all(rule == want for rule in lists.values())


def test_sections_and_the_catch_all_section():
    text = (
        "[S1, S4]\nif c1=H then 1; elif c4=H then 4\nelse 1\n"
        "[*]  # the others\nif c2>=M then 2 else 3\n"
    )
    lists = parse_list_file(text, FOUR)
    highway = parse_decision_list("if c1=H then 1; elif c4=H then 4; else 1")
    surface = parse_decision_list("if c2>=M then 2; else 3")
    assert lists == {"S1": highway, "S2": surface, "S3": surface, "S4": highway}
    # the policy tables are what the controller acts on: state HLLH (c1=H) -> phase 1
    assert lists["S1"].policy_table()[2 * 27 + 2] == 0
    assert lists["S2"].policy_table()[0] == 2


def test_a_list_is_parsed_for_each_agents_own_phase_count():
    lists = parse_list_file("if c1=H then 1 else 2", {"A": 2, "B": 3})
    assert lists["A"].n_phases == 2 and lists["B"].n_phases == 3
    assert lists["A"].policy_table().shape == (9,) and lists["B"].policy_table().shape == (27,)
    with pytest.raises(DecisionListSyntaxError, match=r"agent A, 2 phases.*phase 3 is out"):
        parse_list_file("if c1=H then 3 else 1", {"A": 2, "B": 3})


def test_a_syntax_error_names_the_file_section_line_and_token(tmp_path):
    path = tmp_path / "mine.txt"
    path.write_text("# lists\n[S1]\nif c1=H then 1 else 1\n\n[*]\nif c2=H thne 2\nelse 2\n")
    with pytest.raises(DecisionListSyntaxError) as info:
        read_list_file(path, FOUR)
    err = info.value
    assert (err.line, err.column, err.token) == (6, 9, "thne")  # the file's line, not the section's
    text = str(err)
    assert "mine.txt" in text and "section [*]" in text and "line 6, column 9" in text
    assert "if c2=H thne 2" in text


@pytest.mark.parametrize(
    ("text", "match"),
    [
        (
            "[S9]\nif c1=H then 1 else 1\n",
            r"line 1: unknown agent 'S9'.*\['S1', 'S2', 'S3', 'S4'\]",
        ),
        (
            "[S1]\nif c1=H then 1 else 1\n[S1 S2]\nif c1=H then 2 else 2\n",
            r"line 3: agent 'S1' already has the list of line 1",
        ),
        ("[S1]\nif c1=H then 1 else 1\n", r"no list for agents \['S2', 'S3', 'S4'\]"),
        ("if c1=H then 1 else 1\n[S1]\nif c1=H then 1 else 1\n", r"line 1 holds text before"),
        ("[ ]\nif c1=H then 1 else 1\n", r"line 1: the header \[\] names no agent"),
        ("[*]\nif c1=H then 1 else 1\n[*]\nif c1=H then 1 else 1\n", r"a second \[\*\] section"),
    ],
)
def test_bad_layouts_are_named(text, match):
    with pytest.raises(ValidationError, match=match):
        parse_list_file(text, FOUR, source="f.txt")


def test_an_empty_section_is_a_syntax_error_at_its_end():
    with pytest.raises(DecisionListSyntaxError, match=r"section \[S1\].*'if' at the start"):
        parse_list_file("[S1]\n[*]\nif c1=H then 1 else 1\n", FOUR)


def test_a_missing_file_is_a_validation_error(tmp_path):
    with pytest.raises(ValidationError, match="cannot read the decision-list file"):
        read_list_file(tmp_path / "nope.txt", FOUR)


def test_tables_match_the_texts_parsed_alone():
    text = "[S2]\nif (c1=H or c3>M) and not c2=L then 3 else 4\n[*]\nif c4<H then 1 else 2\n"
    lists = parse_list_file(text, FOUR)
    alone = parse_decision_list("if (c1=H or c3>M) and not c2=L then 3 else 4")
    np.testing.assert_array_equal(lists["S2"].policy_table(), alone.policy_table())
