#!/usr/bin/env python3
"""The JSON Schemas of docs/schemas/ against the files and the loaders.

usage: schema_test.py LPV [SOURCE_DIR]

LPV is the built CLI (lpv), SOURCE_DIR the repository (default: two levels
above this file). Needs Python 3 and jsonschema (Debian's python3-jsonschema;
run it with /usr/bin/python3). Checks, in a few seconds:

  a. every *.json under problems/ and examples/ (recursively), and every JSON file under
     tests/ whose "format" is an lpv format ("lpv-..."), is valid against the
     schema of its "format"; a file whose format has no schema fails. Files
     lpv writes are checked too: a gain table (synthesize --table-out),
     evidence packages (certify / synthesize --evidence) and campaign results
     (campaign --out), generated here from small inline inputs;
  b. malformed samples, written to a temporary directory: the schema (with
     strict JSON parsing) rejects each one AND the loader rejects it
     (`lpv validate FILE` exits 2; `lpv verify DIR` 2 or 3; `lpv campaign
     merge FILE` 2). Samples marked "loader only" break a rule a JSON Schema
     cannot express (comparisons between values, sizes across fields, names
     across lists, files a campaign refers to): there the test checks that
     the loader rejects them and that the schema indeed accepts them, so that
     the list of what the schemas cannot check (docs/formats.md) stays true;
  c. the converse: `lpv validate FILE` exits 0 on every valid file of (a)
     (problems/ and the tests/ fixtures; campaign files resolve their model
     and table relative to their own directory), and the generated outputs
     are accepted by `lpv verify` and `lpv campaign merge`;
  d. every ```json block of docs/formats.md is a complete document, valid
     against its schema and accepted by `lpv validate` (a campaign's model
     and table are taken from problems/ by file name); fragments are in
     ```jsonc blocks, which are not checked;
  e. docs/schemas/ is what tests/docs/make_schemas.py writes (the schemas are
     generated: JSON Schema cannot compare lengths, so rectangular matrices
     are enumerated over the row lengths).

Strict JSON parsing means what every lpv loader does: NaN and Infinity are
not JSON, and duplicate keys are refused (Python's json keeps the last
value). A schema cannot say either.
"""

import concurrent.futures
import copy
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

try:
    import jsonschema
except ImportError:  # pragma: no cover
    print("schema_test: skipped: needs jsonschema (python3-jsonschema; run with /usr/bin/python3)")
    sys.exit(77)  # CTest's SKIP_RETURN_CODE

EXPECTED_SCHEMAS = {
    "lpv-problem/1": "lpv-problem-1.schema.json",
    "lpv-gain-table/1": "lpv-gain-table-1.schema.json",
    "lpv-campaign/1": "lpv-campaign-1.schema.json",
    "lpv-campaign-results/1": "lpv-campaign-results-1.schema.json",
    "lpv-nonlinear/1": "lpv-nonlinear-1.schema.json",
    "lpv-plant/1": "lpv-plant-1.schema.json",
    "lpv-evidence/1": "lpv-evidence-1.schema.json",
}


class NotJson(ValueError):
    pass


def strict_parse(text):
    """(document, has_duplicate_keys); NotJson for NaN/Infinity or bad syntax."""
    duplicates = []

    def constant(name):
        raise NotJson(f"{name} is not JSON")

    def pairs(items):
        keys = [k for k, _ in items]
        if len(set(keys)) != len(keys):
            duplicates.append(keys)
        return dict(items)

    try:
        doc = json.loads(text, parse_constant=constant, object_pairs_hook=pairs)
    except json.JSONDecodeError as e:
        raise NotJson(str(e)) from e
    return doc, bool(duplicates)


class Schemas:
    def __init__(self, directory):
        self.validators = {}
        self.problems = []
        for fmt, name in EXPECTED_SCHEMAS.items():
            path = os.path.join(directory, name)
            if not os.path.isfile(path):
                self.problems.append(f"missing schema {path} for {fmt}")
                continue
            with open(path, encoding="utf-8") as f:
                schema = json.load(f)
            try:
                jsonschema.Draft202012Validator.check_schema(schema)
            except jsonschema.SchemaError as e:
                self.problems.append(f"{name}: not a valid draft 2020-12 schema: {e.message}")
                continue
            const = schema.get("properties", {}).get("format", {}).get("const")
            if const != fmt:
                self.problems.append(f"{name}: properties.format.const is {const!r}, expected {fmt!r}")
            self.validators[fmt] = jsonschema.Draft202012Validator(schema)
        for path in sorted(glob.glob(os.path.join(directory, "*.schema.json"))):
            if os.path.basename(path) not in EXPECTED_SCHEMAS.values():
                self.problems.append(f"{path}: a schema this test does not know (add its format here)")

    def errors(self, text, hint=None):
        """Why `text` is not a valid lpv document (empty list: valid), and its format.

        `hint`: the format a malformed sample was made from; its schema judges a
        document whose "format" is missing, not a string or not known."""
        try:
            doc, duplicates = strict_parse(text)
        except NotJson as e:
            return [f"not strict JSON: {e}"], None
        fmt = doc.get("format") if isinstance(doc, dict) else None
        if not isinstance(fmt, str) or fmt not in self.validators:
            if hint in self.validators:
                fmt = hint
            elif not isinstance(fmt, str):
                return ["no \"format\" string: no schema applies"], None
            else:
                return [f"format {fmt!r} has no schema in docs/schemas/"], fmt
        validator = self.validators[fmt]
        found = []
        if duplicates:
            found.append("duplicate keys (every lpv loader refuses them)")
        for e in sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path)):
            where = "/".join(str(p) for p in e.absolute_path) or "(document)"
            found.append(f"{where}: {e.message[:160]}")
        return found, fmt


def run(command, timeout=120):
    r = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    return r.returncode, (r.stderr.strip() or r.stdout.strip())


def dump(doc):
    return json.dumps(doc, indent=1) + "\n"


def modified(base, change):
    doc = copy.deepcopy(base)
    change(doc)
    return doc


def setter(*path_and_value):
    *path, value = path_and_value

    def change(doc):
        target = doc
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value

    return change


def deleter(*path):
    def change(doc):
        target = doc
        for key in path[:-1]:
            target = target[key]
        del target[path[-1]]

    return change


# ---------------------------------------------------------------------------
# Small valid inputs (inline, so that the samples do not depend on problems/).
# ---------------------------------------------------------------------------

PROBLEM = {
    "format": "lpv-problem/1",
    "name": "spring with scheduled stiffness",
    "parameters": [{"name": "rho", "min": 0.0, "max": 1.0, "nominal": 0.0, "rate": 0.5, "grid": [0.0, 0.5, 1.0]}],
    "A": {"affine": {"1": [[0, 1], [-2, -0.5]], "rho": [[0, 0], [-1, 0]]}},
    "B": [[1], [0]],
    "C": [[0, 1]],
    "D": [[0]],
}
POLYTOPE = {
    "format": "lpv-problem/1",
    "name": "two-vertex polytope",
    "A": {"vertices": [[[0, 1], [-1, -0.4]], [[0, 1], [-4, -1.2]]]},
    "Bu": [[0], [1]],
    "simplex_rate": 0.2,
}
# The plant of the model campaign and of the synthesis (a parameter, Bu, named signals).
PLANT = {
    "format": "lpv-problem/1",
    "name": "oscillator with scheduled stiffness and a force input",
    "parameters": [{"name": "rho", "unit": "", "min": 0, "max": 1, "rate": 0.5, "grid": [0, 1]}],
    "A": {"affine": {"1": [[0, 1], [-1, -0.5]], "rho": [[0, 0], [-1, 0]]}},
    "Bu": [[0], [1]],
    "states": [{"name": "x", "unit": "m"}, {"name": "v", "unit": "m/s"}],
    "inputs": [{"name": "u", "unit": "N"}],
}
TABLE = {
    "format": "lpv-gain-table/1",
    "name": "plant damper",
    "version": 1,
    "grid": [{"name": "rho", "unit": "", "points": [0, 1]}],
    "states": [{"name": "x", "unit": "m"}, {"name": "v", "unit": "m/s"}],
    "inputs": [{"name": "u", "unit": "N"}],
    "references": [],
    "nodes": [{"K": [[1, 1]], "Kr": [[]], "x_trim": [0, 0], "u_trim": [0]},
              {"K": [[0.5, 1]], "Kr": [[]], "x_trim": [0, 0], "u_trim": [0]}],
}
CAMPAIGN = {
    "format": "lpv-campaign/1",
    "name": "tiny lesson campaign",
    "integrator": "rk4",
    "dt": 0.01,
    "duration": 1,
    "criteria": {"peak_error": 1},
    "transitions": [{"name": "ramp", "schedule": {"type": "ramp", "from": 0, "to": 1, "start": 0.2, "rate": 0.9}}],
    "faults": [{"name": "latency", "kind": "latency", "value": 2}],
}
MODEL_CAMPAIGN = {
    "format": "lpv-campaign/1",
    "name": "tiny model campaign",
    "scenario": "model",
    "model": "plant.json",
    "table": "plant_table.json",
    "control_limit": 5,
    "conditioner": {"tau": 0.05},
    "integrator": "rk4",
    "dt": 0.01,
    "duration": 1,
    "transitions": [{"name": "ramp", "schedule": {"type": "ramp", "from": 0, "to": 1, "start": 0, "rate": 0.5},
                     "disturbance": {"type": "step", "at": 0.1, "to": 0.1}}],
    "monte_carlo": {"runs": 1, "uncertainty": {"A": [0.9, 1.1], "Bu": [0.8, 1.2]}},
}
NONLINEAR = {
    "format": "lpv-nonlinear/1",
    "name": "pumped Duffing oscillator",
    "parameters": [{"name": "k", "unit": "N/m", "min": 1, "max": 9, "nominal": 1, "rate": 1}],
    "states": ["x", "v"],
    "constants": {"c": 0.4},
    "f": ["v", "-k * x - c * v - 0.05 * x^3"],
}

PLANT_FILE = {
    "format": "lpv-plant/1",
    "name": "pendulum with a scheduled length",
    "parameters": [{"name": "L", "unit": "m", "min": 0.5, "max": 1.5, "rate": 0.1}],
    "states": [{"name": "theta", "unit": "rad"}, {"name": "omega", "unit": "rad/s"}],
    "inputs": [{"name": "torque", "unit": "N m", "min": -2, "max": 2}],
    "constants": {"g": 9.81},
    "tables": {"drag": {"breakpoints": [[-10, 0, 10]], "values": [5, 0, 5]}},
    "definitions": [{"name": "J", "value": "L^2"}],
    "f": ["omega", "(-g * L * sin(theta) - drag(omega) * omega + torque) / J"],
    "outputs": [{"name": "height", "unit": "m", "value": "-L * cos(theta)"}],
}

# The format each sample's name starts with.
SAMPLE_FORMATS = {"problem": "lpv-problem/1", "table": "lpv-gain-table/1", "campaign": "lpv-campaign/1",
                  "nonlinear": "lpv-nonlinear/1", "plant": "lpv-plant/1", "evidence": "lpv-evidence/1", "results": "lpv-campaign-results/1"}


def nested(depth):
    return "[" * depth + "]" * depth


# ---------------------------------------------------------------------------
# Malformed samples: (name, format key for the base, text, mode).
# mode "both": schema and loader reject it; "loader": the loader rejects it,
# a JSON Schema cannot express the rule (the comment says which).
# ---------------------------------------------------------------------------


def file_samples():
    P, T, C, M, N = PROBLEM, TABLE, CAMPAIGN, MODEL_CAMPAIGN, NONLINEAR
    j = dump
    s = []

    def both(name, doc_or_text):
        s.append((name, doc_or_text if isinstance(doc_or_text, str) else j(doc_or_text), "both"))

    def loader_only(name, doc_or_text):
        s.append((name, doc_or_text if isinstance(doc_or_text, str) else j(doc_or_text), "loader"))

    # lpv-problem/1
    both("problem_name_not_string", modified(P, setter("name", 3)))
    both("problem_missing_A", modified(P, deleter("A")))
    both("problem_missing_format", modified(P, deleter("format")))
    both("problem_wrong_format", modified(P, setter("format", "lpv-problem/2")))
    both("problem_top_level_array", "[1, 2]\n")
    both("problem_unknown_top_key", modified(P, setter("comment", "unknown keys are refused")))
    both("problem_unknown_parameter_key", modified(P, setter("parameters", 0, "units", "m")))
    both("problem_unknown_signal_key", modified(P, setter("states", [{"name": "x", "units": "m"}, {"name": "v"}])))
    both("problem_signals_as_strings", modified(P, setter("states", ["x", "v"])))
    both("problem_non_rectangular_matrix", modified(P, setter("B", [[1, 2], [0]])))
    both("problem_empty_matrix_row", modified(P, setter("B", [[], []])))
    both("problem_nan_string_entry", modified(P, setter("B", [["NaN"], [0]])))
    both("problem_boolean_entry", modified(P, setter("B", [[True], [0]])))
    both("problem_entry_above_1e100", modified(P, setter("B", [[1e101], [0]])))
    both("problem_range_above_1e100", modified(P, setter("parameters", 0, "min", -1e200)))
    both("problem_overflowing_literal", '{"format": "lpv-problem/1", "A": [[1e999]]}\n')
    both("problem_nan_literal", '{"format": "lpv-problem/1", "A": [[NaN]]}\n')
    both("problem_trim_not_object", modified(P, setter("trim", [0, 0])))
    both("problem_trim_unknown_key", modified(P, setter("trim", {"x": [[0, 0]] * 3, "z": []})))
    both("problem_trim_without_x", modified(P, setter("trim", {"u": [[0]] * 3})))
    both("problem_trim_without_parameters", modified(P, lambda d: (d.pop("parameters"), d.update(
        A=[[0, 1], [-2, -0.5]], trim={"x": [[0, 0]]}))))
    loader_only("problem_trim_wrong_count", modified(P, setter("trim", {"x": [[0, 0]] * 2})))
    loader_only("problem_trim_wrong_size", modified(P, setter("trim", {"x": [[0, 0, 0]] * 3})))
    both("problem_duplicate_key", '{"format": "lpv-problem/1", "A": [[-1]], "A": [[-2]]}\n')
    both("problem_nominal_as_string", modified(P, setter("parameters", 0, "nominal", "0.5")))
    both("problem_rate_interval_excluding_0", modified(P, setter("parameters", 0, "rate", [0.1, 0.5])))
    both("problem_rate_interval_lo_above_hi", modified(P, setter("parameters", 0, "rate", [0.5, -0.5])))
    both("problem_rate_interval_of_3", modified(P, setter("parameters", 0, "rate", [-1, 0, 1])))
    both("problem_negative_rate", modified(P, setter("parameters", 0, "rate", -1)))
    both("problem_rate_word", modified(P, setter("parameters", 0, "rate", "fast")))
    both("problem_rate_above_1e100", modified(P, setter("parameters", 0, "rate", 1e150)))
    both("problem_empty_grid", modified(P, setter("parameters", 0, "grid", [])))
    both("problem_parameter_name_with_star", modified(P, setter("parameters", 0, "name", "a*b")))
    both("problem_parameter_name_1", modified(P, setter("parameters", 0, "name", "1")))
    both("problem_parameter_without_name", modified(P, deleter("parameters", 0, "name")))
    both("problem_parameters_as_object", modified(P, setter("parameters", {"rho": {}})))
    both("problem_matrix_object_two_keys", modified(P, setter("B", {"affine": {"1": [[1], [0]]}, "grid": []})))
    both("problem_unknown_matrix_form", modified(P, setter("B", {"poly": {"1": [[1], [0]]}})))
    both("problem_empty_polynomial", modified(P, setter("B", {"affine": {}})))
    both("problem_monomial_empty_factor", modified(P, setter("A", "affine", "rho**rho", [[0, 0], [0, 0]])))
    both("problem_monomial_without_parameters",
         {"format": "lpv-problem/1", "A": {"affine": {"1": [[-1]], "rho": [[0]]}}})
    both("problem_one_vertex", {"format": "lpv-problem/1", "A": {"vertices": [[[-1]]]}})
    both("problem_polytope_with_parameters",
         modified(POLYTOPE, setter("parameters", [{"name": "r", "min": 0, "max": 1}])))
    both("problem_polytope_with_affine_matrix",
         modified(POLYTOPE, lambda d: d.update(parameters=[], Bu={"affine": {"1": [[0], [1]]}})))
    both("problem_simplex_rate_on_a_box", modified(P, setter("simplex_rate", 0.1)))
    both("problem_grid_matrix_without_parameters", {"format": "lpv-problem/1", "A": {"grid": [[[-1]]]}})
    both("problem_D_without_B", {"format": "lpv-problem/1", "A": [[-1]], "C": [[1]], "D": [[0]]})
    both("problem_Du_without_Bu", modified(P, setter("Du", [[0]])))
    both("problem_outputs_without_C", {"format": "lpv-problem/1", "A": [[-1]], "outputs": [{"name": "z"}]})
    both("problem_reference_not_object", modified(P, setter("reference", "a paper")))
    # Comparisons between values, sizes across matrices, names across lists:
    # not expressible in JSON Schema.
    loader_only("problem_min_not_below_max", modified(P, setter("parameters", 0, "max", 0.0)))
    loader_only("problem_grid_not_increasing", modified(P, setter("parameters", 0, "grid", [0, 0.5, 0.5, 1])))
    loader_only("problem_grid_outside_range", modified(P, setter("parameters", 0, "grid", [0, 2])))
    loader_only("problem_nominal_outside_range", modified(P, setter("parameters", 0, "nominal", 3)))
    loader_only("problem_unknown_parameter_in_monomial", modified(P, setter("A", "affine", "sigma", [[0, 0], [0, 0]])))
    loader_only("problem_duplicate_monomial", modified(P, setter("A", "affine", " rho", [[0, 0], [0, 0]])))
    loader_only("problem_duplicate_parameter", modified(P, lambda d: d["parameters"].append(dict(d["parameters"][0]))))
    loader_only("problem_B_wrong_rows", modified(P, setter("B", [[1]])))
    loader_only("problem_A_not_square", modified(P, setter("A", [[1, 2]])))
    loader_only("problem_grid_matrix_count", modified(PLANT, setter("A", {"grid": [[[-1, 0], [0, -1]]]})))
    loader_only("problem_states_count", modified(P, setter("states", [{"name": "x"}])))
    loader_only("problem_duplicate_signal_names", modified(P, setter("states", [{"name": "x"}, {"name": "x"}])))
    loader_only("problem_nested_deeper_than_64",
                '{"format": "lpv-problem/1", "reference": {"a": ' + nested(70) + '}, "A": [[-1]]}\n')

    # lpv-gain-table/1
    both("table_missing_references", modified(T, deleter("references")))
    both("table_version_0", modified(T, setter("version", 0)))
    both("table_version_string", modified(T, setter("version", "1")))
    both("table_unknown_key", modified(T, setter("comment", "x")))
    both("table_unknown_node_key", modified(T, setter("nodes", 0, "x_trm", [0, 0])))
    both("table_unknown_axis_key", modified(T, setter("grid", 0, "units", "")))
    both("table_signal_without_unit", modified(T, deleter("states", 0, "unit")))
    both("table_no_axes", modified(T, setter("grid", [])))
    both("table_nine_axes", modified(T, lambda d: d.update(
        grid=[{"name": f"p{i}", "unit": "", "points": [0]} for i in range(9)], nodes=d["nodes"][:1])))
    both("table_K_without_rows", modified(T, setter("nodes", 0, "K", [])))
    both("table_K_ragged", modified(T, setter("nodes", 1, "K", [[1, 1], [2]])))
    both("table_Kr_rows_without_references", modified(T, setter("nodes", 0, "Kr", [[1]])))
    both("table_u_trim_above_1e100", modified(T, setter("nodes", 0, "u_trim", [1e101])))
    both("table_empty_state_name", modified(T, setter("states", 0, "name", "")))
    both("table_wrong_format", modified(T, setter("format", "lpv-gain-table/2")))
    both("table_version_fractional", modified(T, setter("version", 1.5)))
    both("table_duplicate_key", dump(T).replace('"version": 1,', '"version": 1, "version": 2,', 1))
    # K must be inputs x states, one node per grid point: sizes across fields.
    loader_only("table_K_wrong_size", modified(T, setter("nodes", 0, "K", [[1, 1, 1]])))
    loader_only("table_node_count", modified(T, lambda d: d["nodes"].pop()))
    loader_only("table_points_not_increasing", modified(T, setter("grid", 0, "points", [1, 0])))
    loader_only("table_duplicate_state_names", modified(T, setter("states", 1, "name", "x")))

    # lpv-campaign/1 (lesson scenario)
    both("campaign_missing_name", modified(C, deleter("name")))
    both("campaign_unknown_key", modified(C, setter("comment", "x")))
    both("campaign_unknown_criterion", modified(C, setter("criteria", {"rms": 1})))
    both("campaign_criterion_not_number", modified(C, setter("criteria", {"rms_error": "1"})))
    both("campaign_unknown_scenario", modified(C, setter("scenario", "plant")))
    both("campaign_unknown_integrator", modified(C, setter("integrator", "euler")))
    both("campaign_dt_0", modified(C, setter("dt", 0)))
    both("campaign_negative_seed", modified(C, setter("seed", -1)))
    both("campaign_fractional_seed", modified(C, setter("seed", 1.5)))
    both("campaign_recovery_tolerance_0", modified(C, setter("recovery_tolerance", 0)))
    both("campaign_no_runs", modified(C, lambda d: (d.pop("transitions"), d.pop("faults"))))
    both("campaign_transitions_not_array", modified(C, setter("transitions", {})))
    both("campaign_unknown_transition_key", modified(C, setter("transitions", 0, "start", 1)))
    both("campaign_unknown_signal_type", modified(C, setter("transitions", 0, "schedule", {"type": "square"})))
    both("campaign_signal_without_type", modified(C, setter("transitions", 0, "schedule", {"value": 1})))
    both("campaign_signal_as_string", modified(C, setter("transitions", 0, "schedule", "0.5")))
    both("campaign_step_without_at", modified(C, setter("transitions", 0, "reference", {"type": "step", "to": 1})))
    both("campaign_ramp_rate_0", modified(C, setter("transitions", 0, "schedule", "rate", 0)))
    both("campaign_sum_without_terms", modified(C, setter("transitions", 0, "disturbance", {"type": "sum"})))
    both("campaign_monte_carlo_negative_runs", modified(C, setter("monte_carlo", {"runs": -1})))
    both("campaign_monte_carlo_unknown_key", modified(C, setter("monte_carlo", {"runs": 1, "count": 3})))
    both("campaign_lesson_uncertainty_A", modified(C, setter("monte_carlo", {"runs": 1, "uncertainty": {"A": [1, 1]}})))
    both("campaign_input_factor_not_positive",
         modified(C, setter("monte_carlo", {"runs": 1, "uncertainty": {"g": [-1, 1]}})))
    both("campaign_fractional_delay", modified(C, setter("monte_carlo", {"runs": 1, "delay_samples": [0, 1.5]})))
    both("campaign_negative_noise", modified(C, setter("monte_carlo", {"runs": 1, "sensor_noise": -1})))
    both("campaign_range_of_3", modified(C, setter("monte_carlo", {"runs": 1, "sensor_bias": [0, 1, 2]})))
    both("campaign_unknown_fault_kind", modified(C, setter("faults", 0, "kind", "meteor")))
    both("campaign_fault_without_kind", modified(C, setter("faults", [{"name": "x"}])))
    both("campaign_state_of_a_latency", modified(C, setter("faults", 0, "state", 0)))
    both("campaign_fractional_latency", modified(C, setter("faults", 0, "value", 2.5)))
    both("campaign_control_limit_fault_without_value", modified(C, setter("faults", [{"kind": "control_limit"}])))
    both("campaign_negative_fault_start", modified(C, setter("faults", [{"kind": "schedule_dropout", "start": -1}])))
    both("campaign_sensor_state_of_the_lesson", modified(C, setter("faults", [{"kind": "position_bias", "state": 2}])))
    both("campaign_one_lesson_node", modified(C, setter("nodes", [0.5])))
    both("campaign_lesson_with_model_key", modified(C, setter("model", "plant.json")))
    # Wrong types (were exit status 1), the magnitude limit, ranges, signal keys, duplicate keys.
    both("campaign_integrator_not_string", modified(C, setter("integrator", 4)))
    both("campaign_transition_name_not_string", modified(C, setter("transitions", 0, "name", 5)))
    both("campaign_fault_name_not_string", modified(C, setter("faults", 0, "name", 5)))
    both("campaign_nodes_number", modified(C, setter("nodes", 5)))
    both("campaign_nodes_string", modified(C, setter("nodes", "0,1")))
    both("campaign_duration_above_1e100", modified(C, setter("duration", 1e300)))
    both("campaign_signal_value_above_1e100", modified(C, setter("transitions", 0, "schedule", "to", 1e101)))
    both("campaign_overflowing_literal", dump(C).replace('"duration": 1,', '"duration": 1e999,', 1))
    both("campaign_negative_criterion", modified(C, setter("criteria", {"peak_error": -1})))
    both("campaign_negative_rtol", modified(C, setter("rtol", -1e-6)))
    both("campaign_rtol_1", modified(C, setter("rtol", 1)))
    both("campaign_negative_atol", modified(C, setter("atol", -1e-9)))
    both("campaign_unknown_signal_key", modified(C, setter("transitions", 0, "schedule", {
        "type": "reversal", "from": 0, "to": 1, "start": 0.2, "rate": 0.9, "hld": 1})))
    both("campaign_unknown_lesson_signal_key", modified(C, setter("transitions", 0, "schedule", {
        "type": "lesson_schedule", "scale": 2})))
    both("campaign_duplicate_key", dump(C).replace('"duration": 1,', '"duration": 1, "duration": 2,', 1))
    # lpv-campaign/1 (model scenario: plant.json and plant_table.json next to it)
    both("campaign_model_without_table", modified(M, deleter("table")))
    both("campaign_model_with_nodes", modified(M, setter("nodes", [0, 1])))
    both("campaign_model_control_limit_0", modified(M, setter("control_limit", 0)))
    both("campaign_model_unknown_conditioner_key", modified(M, setter("conditioner", {"tau": 0.1, "rate": 1})))
    both("campaign_model_conditioner_tau_0", modified(M, setter("conditioner", {"tau": 0})))
    # Comparisons, and what the referenced files hold: not expressible.
    loader_only("campaign_duration_below_dt", modified(C, lambda d: d.update(dt=1, duration=0.5)))
    loader_only("campaign_more_than_1e9_samples", modified(C, lambda d: d.update(dt=0.001, duration=1e7)))
    loader_only("campaign_inverted_range",
                modified(C, setter("monte_carlo", {"runs": 1, "uncertainty": {"a": [1.2, 0.8]}})))
    loader_only("campaign_lesson_nodes_not_increasing", modified(C, setter("nodes", [0.5, 0.2])))
    loader_only("campaign_model_missing_file", modified(M, setter("model", "no_such_plant.json")))
    loader_only("campaign_model_tracked_state_out_of_range", modified(M, setter("tracked_state", 2)))
    loader_only("campaign_model_reference_without_table_reference",
                modified(M, setter("transitions", 0, "reference", 1)))
    loader_only("campaign_model_schedule_unknown_parameter",
                modified(M, setter("transitions", 0, "schedule", {"speed": 1})))
    # (the schema cannot tell a linear plant, whose factors are A and Bu > 0, from a nonlinear one's constants)
    loader_only("campaign_model_input_factor_not_positive",
                modified(M, setter("monte_carlo", "uncertainty", "Bu", [0, 1])))
    loader_only("campaign_model_lesson_uncertainty",
                modified(M, setter("monte_carlo", "uncertainty", {"a": [0.9, 1.1]})))

    # lpv-nonlinear/1
    both("nonlinear_unknown_key", modified(N, setter("g", [])))
    both("nonlinear_without_parameters", modified(N, deleter("parameters")))
    both("nonlinear_no_parameter", modified(N, setter("parameters", [])))
    both("nonlinear_unknown_parameter_key", modified(N, setter("parameters", 0, "units", "N/m")))
    both("nonlinear_rate_interval_excluding_0", modified(N, setter("parameters", 0, "rate", [1, 2])))
    both("nonlinear_states_as_objects", modified(N, setter("states", [{"name": "x"}, {"name": "v"}])))
    both("nonlinear_no_state", modified(N, lambda d: d.update(states=[], f=[])))
    both("nonlinear_duplicate_state", modified(N, setter("states", ["x", "x"])))
    both("nonlinear_empty_state_name", modified(N, setter("states", ["x", ""])))
    both("nonlinear_inputs_as_string", modified(N, setter("inputs", "u")))
    both("nonlinear_constant_as_string", modified(N, setter("constants", "c", "0.4")))
    both("nonlinear_constant_above_1e100", modified(N, setter("constants", "c", 1e101)))
    both("nonlinear_constants_as_list", modified(N, setter("constants", [0.4])))
    both("nonlinear_f_shorter_than_states", modified(N, lambda d: d["f"].pop()))
    both("nonlinear_expression_not_string", modified(N, setter("f", 1, 0)))
    both("nonlinear_empty_expression", modified(N, setter("f", 1, "  ")))
    both("nonlinear_expression_bad_character", modified(N, setter("f", 1, "-k * x # stiffness")))
    both("nonlinear_expression_with_comma", modified(N, setter("f", 1, "-k * x, v")))
    both("nonlinear_name_not_string", modified(N, setter("name", 1)))
    both("nonlinear_reference_not_object", modified(N, setter("reference", "x")))
    both("nonlinear_duplicate_key", dump(N).replace('"c": 0.4', '"c": 0.4, "c": 0.5', 1))
    # Expressions parsed against the names, f(0, rho) = 0, names across lists.
    loader_only("nonlinear_expression_unknown_name", modified(N, setter("f", 1, "-q * x")))
    loader_only("nonlinear_expression_unknown_function", modified(N, setter("f", 1, "-tan(x)")))
    loader_only("nonlinear_expression_unbalanced", modified(N, setter("f", 1, "-(k * x")))
    loader_only("nonlinear_expression_syntax", modified(N, setter("f", 1, "-k * x -")))
    loader_only("nonlinear_f_not_0_at_origin", modified(N, setter("f", 1, "1 - k * x")))
    loader_only("nonlinear_state_named_like_parameter", modified(N, setter("states", ["x", "k"])))
    loader_only("nonlinear_constant_named_like_state", modified(N, setter("constants", "x", 1)))

    # lpv-plant/1
    L = PLANT_FILE
    both("plant_unknown_key", modified(L, setter("trims", [])))
    both("plant_without_f", modified(L, deleter("f")))
    both("plant_no_state", modified(L, lambda d: d.update(states=[], f=[])))
    both("plant_states_as_strings", modified(L, setter("states", ["theta", "omega"])))
    both("plant_unknown_state_key", modified(L, setter("states", 0, "units", "rad")))
    both("plant_input_limit_as_string", modified(L, setter("inputs", 0, "max", "2")))
    both("plant_f_shorter_than_states", modified(L, lambda d: d["f"].pop()))
    both("plant_expression_bad_character", modified(L, setter("f", 0, "omega # rate")))
    both("plant_table_without_values", modified(L, deleter("tables", "drag", "values")))
    both("plant_table_four_axes", modified(L, setter("tables", "drag", "breakpoints", [[0, 1]] * 4)))
    both("plant_table_one_breakpoint", modified(L, setter("tables", "drag", "breakpoints", [[0]])))
    both("plant_table_bad_extrapolation", modified(L, setter("tables", "drag", "extrapolation", "cubic")))
    both("plant_table_value_as_string", modified(L, setter("tables", "drag", "values", 1, "0")))
    both("plant_definition_without_value", modified(L, deleter("definitions", 0, "value")))
    both("plant_output_unknown_key", modified(L, setter("outputs", 0, "expr", "theta")))
    both("plant_trim_unknown_key", modified(L, setter("trim", {"condition": ["theta = 0"]})))
    both("plant_trim_condition_without_comparator", modified(L, setter("trim", {"conditions": ["theta"]})))
    both("plant_trim_initial_as_string", modified(L, setter("trim", {"initial": {"theta": "0"}})))
    loader_only("plant_trim_over_determined", modified(L, setter("trim", {"conditions": ["theta = 0", "torque = 0"]})))
    loader_only("plant_trim_initial_of_output", modified(L, setter("trim", {"initial": {"height": 0}})))
    # Names across lists, breakpoint order, sizes, expressions against names.
    loader_only("plant_constant_named_like_state", modified(L, setter("constants", "omega", 1)))
    loader_only("plant_table_named_like_function", dump(L).replace('"drag"', '"sin"', 1))
    loader_only("plant_breakpoints_not_increasing", modified(L, setter("tables", "drag", "breakpoints", [[-10, 10, 0]])))
    loader_only("plant_table_values_wrong_size", modified(L, setter("tables", "drag", "values", [5, 0])))
    loader_only("plant_table_call_wrong_arity", modified(L, setter("f", 1, "drag(omega, theta)")))
    loader_only("plant_expression_unknown_name", modified(L, setter("f", 1, "-q * theta")))
    loader_only("plant_definition_uses_later_name", modified(L, setter("definitions", 0, "value", "height")))
    loader_only("plant_input_min_above_max", modified(L, setter("inputs", 0, "min", 3)))
    return s


def evidence_samples(document):
    """(name, change of evidence.json or of a copied file, expected exit status of lpv verify, mode)."""
    E = document
    s = []

    def both(name, doc, status):
        s.append((name, ("evidence.json", dump(doc)), status, "both"))

    both("evidence_missing_files", modified(E, deleter("files")), 2)
    both("evidence_files_not_list", modified(E, setter("files", "model.json")), 2)
    both("evidence_wrong_format", modified(E, setter("format", "lpv-evidence/2")), 2)
    both("evidence_file_name_with_path", modified(E, setter("files", 0, "name", "../model.json")), 2)
    both("evidence_unknown_subject", modified(E, setter("subject", "thing")), 2)
    both("evidence_missing_result", modified(E, deleter("result")), 2)
    both("evidence_margin_not_number", modified(E, setter("result", "margin", "0.1")), 2)
    both("evidence_ragged_P", modified(E, setter("result", "certificate", "P", 0, [[1], [0, 1]])), 2)
    both("evidence_symmetric_rate_as_number", modified(E, setter("parameters", 0, "rate", 0.5)), 2)
    both("evidence_time_scale_not_number", modified(E, setter("result", "scaling", "time_scale", "4")), 2)
    both("evidence_negative_exponent", modified(E, setter("result", "certificate", "basis", [[-1]])), 3)
    both("evidence_max_cells_0", modified(E, setter("settings", "max_cells", 0)), 3)
    # Wrong types and missing keys (were exit status 1 or, for -1, 3).
    both("evidence_missing_settings", modified(E, deleter("settings")), 2)
    both("evidence_max_cells_string", modified(E, setter("settings", "max_cells", "7")), 2)
    both("evidence_negative_polytope_vertices", modified(E, setter("polytope_vertices", -1)), 2)
    s.append(("evidence_duplicate_key",
              ("evidence.json", dump(E).replace('"format": "lpv-evidence/1",',
                                                '"format": "lpv-evidence/1", "format": "lpv-evidence/1",', 1)),
              2, "both"))
    both("evidence_uppercase_digest",
         modified(E, lambda d: d["files"][0].update(sha256=d["files"][0]["sha256"].upper())), 3)
    # The checksums and the certificate itself are lpv verify's to check.
    s.append(("evidence_changed_model", ("model.json", None), 3, "loader"))
    s.append(("evidence_changed_margin", ("evidence.json", dump(modified(E, setter("result", "margin", 0.2)))), 3,
              "loader"))
    return s


def results_samples(document):
    R = document
    s = []
    s.append(("results_metric_missing", dump(modified(R, deleter("runs", 0, "metrics", "rms_error"))), "both"))
    s.append(("results_metric_null", dump(modified(R, setter("runs", 0, "metrics", "rms_error", None))), "both"))
    s.append(("results_passed_not_boolean", dump(modified(R, setter("runs", 0, "passed", 1))), "both"))
    s.append(("results_wrong_format", dump(modified(R, setter("format", "lpv-campaign/1"))), "both"))
    # Were exit status 1 ("out_of_range.403", "type_error", "cannot create std::vector larger than max_size()").
    s.append(("results_missing_runs", dump(modified(R, deleter("runs"))), "both"))
    s.append(("results_campaign_not_string", dump(modified(R, setter("campaign", 5))), "both"))
    s.append(("results_negative_runs_total", dump(modified(R, setter("runs_total", -1))), "both"))
    s.append(("results_runs_total_string", dump(modified(R, setter("runs_total", "2"))), "both"))
    s.append(("results_unknown_criterion", dump(modified(R, setter("criteria", {"foo": "x"}))), "both"))
    s.append(("results_criterion_not_number", dump(modified(R, setter("criteria", {"rms_error": "x"}))), "both"))
    s.append(("results_duplicate_key",
              dump(R).replace('"format": "lpv-campaign-results/1",',
                              '"format": "lpv-campaign-results/1", "format": "lpv-campaign-results/1",', 1), "both"))
    # Each run exactly once: indices across entries.
    s.append(("results_run_twice", dump(modified(R, setter("runs", 1, "index", 0))), "loader"))
    return s


class Test:
    def __init__(self, lpv, source):
        self.lpv = lpv
        self.source = source
        self.failures = []
        self.counts = {}

    def fail(self, message):
        self.failures.append(message)

    def count(self, key, n=1):
        self.counts[key] = self.counts.get(key, 0) + n

    def check_valid(self, path, label, schemas):
        """Counts or fails `path` against the schema of its format; returns the format (None: none)."""
        with open(path, encoding="utf-8") as f:
            text = f.read()
        errors, fmt = schemas.errors(text)
        if errors:
            self.fail(f"{label}: not valid against its schema: " + "; ".join(errors[:3]))
        else:
            self.count("valid " + label.split("/")[0])
        return fmt

    def main(self, tmp):
        schemas = Schemas(os.path.join(self.source, "docs", "schemas"))
        for p in schemas.problems:
            self.fail(p)
        # docs/schemas/ is generated by make_schemas.py (next to this file).
        sys.dont_write_bytecode = True  # no __pycache__ in the source tree
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import make_schemas  # noqa: E402
        for name, text in make_schemas.schemas().items():
            path = os.path.join(self.source, "docs", "schemas", name)
            with open(path, encoding="utf-8") as f:
                if f.read() != text:
                    self.fail(f"{path} differs from the output of tests/docs/make_schemas.py: edit the "
                              "generator and run it")
        if not schemas.validators:
            return

        # (a) and (c): problems/ and the tests/ fixtures.
        to_validate = []
        for path in sorted(glob.glob(os.path.join(self.source, "problems", "**", "*.json"), recursive=True) +
                           glob.glob(os.path.join(self.source, "examples", "**", "*.json"), recursive=True)):
            rel = os.path.relpath(path, self.source)
            if self.check_valid(path, rel, schemas) is not None:
                to_validate.append((path, rel))
        for path in sorted(glob.glob(os.path.join(self.source, "tests", "**", "*.json"), recursive=True)):
            rel = os.path.relpath(path, self.source)
            try:
                with open(path, encoding="utf-8") as f:
                    doc, _ = strict_parse(f.read())
            except (NotJson, UnicodeDecodeError):
                continue
            fmt = doc.get("format") if isinstance(doc, dict) else None
            if not (isinstance(fmt, str) and fmt.startswith("lpv-")):
                continue  # not an lpv document
            self.check_valid(path, rel, schemas)
            to_validate.append((path, rel))
        self.parallel([(["validate", p], 0, f"lpv validate {rel}") for p, rel in to_validate],
                      "accepted by lpv validate")

        # (a) and (c) for what lpv writes.
        self.written_outputs(tmp, schemas)

        # (d) the examples of docs/formats.md.
        self.doc_examples(tmp, schemas)

        # (b) malformed samples.
        samples_dir = os.path.join(tmp, "samples")
        os.makedirs(samples_dir)
        with open(os.path.join(samples_dir, "plant.json"), "w") as f:
            f.write(dump(PLANT))
        with open(os.path.join(samples_dir, "plant_table.json"), "w") as f:
            f.write(dump(TABLE))
        jobs = []
        for name, text, mode in file_samples():
            path = os.path.join(samples_dir, name + ".json")
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
            self.schema_verdict(schemas, name, text, mode)
            jobs.append((["validate", path], 2, f"malformed sample {name} ({mode})"))
        self.parallel(jobs, "malformed samples rejected by lpv validate")

    def doc_examples(self, tmp, schemas):
        path = os.path.join(self.source, "docs", "formats.md")
        if not os.path.isfile(path):
            self.fail(f"{path} is missing")
            return
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
        blocks, current, start = [], None, 0
        for number, line in enumerate(lines, 1):
            if current is None and line.strip() == "```json":
                current, start = [], number
            elif current is not None and line.strip() == "```":
                blocks.append((start, "\n".join(current) + "\n"))
                current = None
            elif current is not None:
                current.append(line)
        if not blocks:
            self.fail("docs/formats.md has no ```json example")
        out = os.path.join(tmp, "doc_examples")
        os.makedirs(out)
        problems = {os.path.basename(p): p for p in
                    glob.glob(os.path.join(self.source, "problems", "**", "*.json"), recursive=True)}
        jobs = []
        for start, text in blocks:
            label = f"docs/formats.md:{start}"
            errors, fmt = schemas.errors(text)
            if errors:
                self.fail(f"{label}: the example is not valid: " + "; ".join(errors[:3]))
                continue
            self.count("valid docs/formats.md examples")
            example = os.path.join(out, f"example_{start}.json")
            with open(example, "w", encoding="utf-8") as f:
                f.write(text)
            if fmt == "lpv-campaign-results/1":
                jobs.append((["campaign", "merge", example], 0, label))
                continue
            if fmt == "lpv-evidence/1":
                continue  # an evidence.json needs its package (section (a) checks generated ones)
            doc, _ = strict_parse(text)
            for key in ("model", "table"):
                name = doc.get(key) if fmt == "lpv-campaign/1" else None
                if isinstance(name, str) and os.path.dirname(name) == "" and name in problems:
                    shutil.copy(problems[os.path.basename(name)], os.path.join(out, name))
            jobs.append((["validate", example], 0, label))
        self.parallel(jobs, "docs/formats.md examples accepted by lpv")

    def schema_verdict(self, schemas, name, text, mode):
        errors, _ = schemas.errors(text, SAMPLE_FORMATS[name.split("_")[0]])
        if mode == "both":
            self.count("malformed samples, schema and loader")
            if not errors:
                self.fail(f"malformed sample {name}: the schema accepts it")
        else:
            self.count("malformed samples, loader only")
            if errors:
                self.fail(f"malformed sample {name} is marked 'loader only' but the schema rejects it "
                          f"({errors[0]}): mark it 'both'")

    def lpv_run(self, args):
        return run([self.lpv] + args)

    def parallel(self, jobs, counter):
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            results = list(pool.map(lambda job: self.lpv_run(job[0]), jobs))
        for (args, expected, label), (status, message) in zip(jobs, results):
            if status != expected:
                self.fail(f"{label}: exit status {status}, expected {expected}: {message[:300]}")
            else:
                self.count(counter)

    def expect(self, args, status, label):
        got, message = self.lpv_run(args)
        if got != status:
            self.fail(f"{label}: `lpv {' '.join(args)}` exited {got}, expected {status}: {message[:300]}")
            return False
        return True

    def written_outputs(self, tmp, schemas):
        out = os.path.join(tmp, "written")
        os.makedirs(out)
        for name, doc in [("problem.json", PROBLEM), ("polytope.json", POLYTOPE), ("plant.json", PLANT),
                          ("plant_table.json", TABLE), ("campaign.json", CAMPAIGN),
                          ("model_campaign.json", MODEL_CAMPAIGN), ("nonlinear.json", NONLINEAR)]:
            path = os.path.join(out, name)
            with open(path, "w") as f:
                f.write(dump(doc))
            self.check_valid(path, "inline/" + name, schemas)
            self.expect(["validate", path], 0, f"inline {name}")
        p = lambda name: os.path.join(out, name)  # noqa: E731
        packages = []
        if self.expect(["certify", p("problem.json"), "--quiet", "--evidence", p("ev_problem")], 0,
                       "certify --evidence"):
            packages.append(p("ev_problem"))
        if self.expect(["certify", p("polytope.json"), "--quiet", "--evidence", p("ev_polytope")], 0,
                       "certify polytope --evidence"):
            packages.append(p("ev_polytope"))
        if self.expect(["certify", "lesson", "--no-search", "--quiet", "--evidence", p("ev_lesson")], 0,
                       "certify lesson --evidence"):
            packages.append(p("ev_lesson"))
        if self.expect(["synthesize", p("plant.json"), "--table-out", p("synthesized_table.json"), "--evidence",
                        p("ev_synthesis")], 0, "synthesize --table-out --evidence"):
            packages.append(p("ev_synthesis"))
            self.check_valid(p("synthesized_table.json"), "written/synthesized_table.json", schemas)
            self.expect(["validate", p("synthesized_table.json")], 0, "validate the synthesized table")
        for package in packages:
            label = "written/" + os.path.basename(package)
            self.check_valid(os.path.join(package, "evidence.json"), label + "/evidence.json", schemas)
            for copied in ("model.json", "table.json"):
                if os.path.exists(os.path.join(package, copied)):
                    self.check_valid(os.path.join(package, copied), f"{label}/{copied}", schemas)
            self.expect(["verify", package], 0, f"lpv verify {label}")
        results = []
        for name in ("campaign.json", "model_campaign.json"):
            target = p(name.replace(".json", "_results.json"))
            if self.expect(["campaign", p(name), "--threads", "1", "--quiet", "--out", target], 0, f"campaign {name}"):
                self.check_valid(target, "written/" + os.path.basename(target), schemas)
                self.expect(["campaign", "merge", target], 0, f"campaign merge {os.path.basename(target)}")
                results.append(target)

        # (b) for evidence packages and campaign results.
        if packages:
            base = packages[0]
            with open(os.path.join(base, "evidence.json")) as f:
                document = json.load(f)
            for name, (file_name, content), status, mode in evidence_samples(document):
                target = os.path.join(tmp, name)
                shutil.copytree(base, target)
                if content is None:
                    with open(os.path.join(target, file_name), "a") as f:
                        f.write(" ")
                else:
                    with open(os.path.join(target, file_name), "w") as f:
                        f.write(content)
                with open(os.path.join(target, "evidence.json")) as f:
                    self.schema_verdict(schemas, name, f.read(), mode)
                if self.expect(["verify", target], status, f"malformed sample {name} ({mode})"):
                    self.count("malformed samples rejected by lpv verify")
        if results:
            with open(results[0]) as f:
                document = json.load(f)
            for name, text, mode in results_samples(document):
                target = os.path.join(tmp, name + ".json")
                with open(target, "w") as f:
                    f.write(text)
                self.schema_verdict(schemas, name, text, mode)
                if self.expect(["campaign", "merge", target], 2, f"malformed sample {name} ({mode})"):
                    self.count("malformed samples rejected by lpv campaign merge")


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    lpv = os.path.abspath(argv[1])
    source = os.path.abspath(argv[2]) if len(argv) > 2 else os.path.dirname(os.path.dirname(
        os.path.dirname(os.path.abspath(__file__))))
    if not os.access(lpv, os.X_OK):
        sys.exit(f"schema_test: {lpv} is not an executable")
    start = time.monotonic()
    test = Test(lpv, source)
    with tempfile.TemporaryDirectory(prefix="lpv_schema_test_") as tmp:
        test.main(tmp)
    for key in sorted(test.counts):
        print(f"schema_test: {key}: {test.counts[key]}")
    print(f"schema_test: {time.monotonic() - start:.1f} s")
    if test.failures:
        for f in test.failures:
            print("FAIL: " + f)
        print(f"schema_test: {len(test.failures)} failure(s)")
        return 1
    print("schema_test: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
