"""docs/camera-path.schema.json against docs/camera-paths.md: every ```json
example the doc says loads is valid under the schema, the refused ones the
schema can see (no key, an unknown value) are invalid, and the paths
`pbpr-batch paths` writes are valid. (The loader itself reads the same
examples in test_camera_path.cpp.)"""

import json
import os
import pathlib
import re
import subprocess

import pytest

jsonschema = pytest.importorskip("jsonschema")

DOCS = pathlib.Path(__file__).resolve().parents[2] / "docs"
SCHEMA = json.loads((DOCS / "camera-path.schema.json").read_text())


def examples():
    return re.findall(r"```json( refused)?\n(.*?)```", (DOCS / "camera-paths.md").read_text(), re.S)


def test_the_schema_is_a_valid_schema():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


def test_the_docs_examples_that_load_are_valid():
    valid = [json.loads(text) for refused, text in examples() if not refused]
    assert len(valid) >= 4
    for path in valid:
        jsonschema.validate(path, SCHEMA, cls=jsonschema.Draft202012Validator)


def test_refused_examples_the_schema_can_see_are_invalid():
    refused = [json.loads(text) for r, text in examples() if r]
    seen = [p for p in refused if p["keys"] == [] or p.get("interpolation") == "cubic"]
    assert len(seen) == 2
    for path in seen:
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(path, SCHEMA, cls=jsonschema.Draft202012Validator)


@pytest.mark.parametrize("kind", ["turntable", "dolly", "crane", "flyover"])
def test_the_paths_pbpr_batch_writes_are_valid(tmp_path, kind):
    out = tmp_path / f"{kind}.json"
    subprocess.run([os.environ["PBPR_BATCH"], "paths", kind, "builtin:sphere", "-o", str(out)],
                   check=True, capture_output=True)
    jsonschema.validate(json.loads(out.read_text()), SCHEMA, cls=jsonschema.Draft202012Validator)
