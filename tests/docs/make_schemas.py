#!/usr/bin/env python3
"""Writes the JSON Schemas of docs/schemas/ (draft 2020-12), one per lpv format.

usage: make_schemas.py [OUT_DIR]        (default: docs/schemas of this repository)

The schemas are generated because JSON Schema cannot compare array lengths:
rectangular matrices and "f as long as states" are enumerated over the
lengths, which nobody should maintain by hand. Edit this file, run it, and
commit both; tests/docs/schema_test.py fails when docs/schemas/ and this
file's output differ. What each schema checks, and what no schema can, is in
docs/formats.md (section 10); the loaders are the truth.
"""
import json
import os
import sys

N_RECT = 128  # matrix row lengths whose equality is checked exactly
N_STATES_ENUMERATED = 64  # state counts for which len(f) == len(states) is checked
D2020 = "https://json-schema.org/draft/2020-12/schema"
LIM = 1e100  # kMaxInputMagnitude of lpv/core/input_limits.h


def num(lim=True, **kw):
    d = {"type": "number"}
    if lim:
        d.update({"minimum": -LIM, "maximum": LIM})
    d.update(kw)
    return d


def rectangular(zero_ok):
    lo = 0 if zero_ok else 1
    alts = [{"items": {"minItems": k, "maxItems": k}} for k in range(lo, N_RECT + 1)]
    alts.append({"items": {"minItems": N_RECT + 1}})
    return {"$comment": f"Every row has the same length (checked exactly for rows of {lo}..{N_RECT} entries; "
                        f"longer rows are only checked by the loader). JSON Schema cannot compare array lengths, "
                        f"so the lengths are enumerated.",
            "anyOf": alts}


# ---------------------------------------------------------------- lpv-problem/1

NAME_PATTERN = "^[^* \\t\\r\\n]+$"
# "1", or names (no '*' or whitespace) joined by '*', with spaces or tabs around each name.
MONOMIAL_PATTERN = "^(1|[ \\t]*[^* \\t\\r\\n]+[ \\t]*(\\*[ \\t]*[^* \\t\\r\\n]+[ \\t]*)*)$"

def parameter_def():
    return {
        "type": "object",
        "additionalProperties": False,
        "required": ["name", "min", "max"],
        "properties": {
            "name": {"type": "string", "pattern": NAME_PATTERN, "not": {"const": "1"},
                     "$comment": "non-empty, no '*' and no whitespace (space, tab, CR, LF), not \"1\""},
            "unit": {"type": "string"},
            "min": {"$ref": "#/$defs/number"},
            "max": {"$ref": "#/$defs/number"},
            "nominal": {"$ref": "#/$defs/number"},
            "rate": {"$ref": "#/$defs/rate"},
            "grid": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/number"}},
        },
        "$comment": "The loader also needs min < max, nominal and grid points inside [min, max] and a strictly "
                    "increasing grid: comparisons a schema cannot express.",
    }


def rate_def():
    return {
        "$comment": "nu >= 0 (|rate| <= nu; 0: time-invariant), [lo, hi] with lo <= 0 <= hi, or \"unbounded\".",
        "anyOf": [
            {"$ref": "#/$defs/number", "minimum": 0},
            {"const": "unbounded"},
            {"type": "array", "minItems": 2, "maxItems": 2,
             "prefixItems": [{"$ref": "#/$defs/number", "maximum": 0}, {"$ref": "#/$defs/number", "minimum": 0}]},
        ],
    }


MATRICES = ["A", "B", "C", "D", "Bu", "Du"]

def has_form(form):
    return {"anyOf": [{"required": [m], "properties": {m: {"type": "object", "required": [form]}}} for m in MATRICES]}


def problem_schema():
    signals = {"$ref": "#/$defs/signals"}
    pm = {"$ref": "#/$defs/parameterMatrix"}
    props = {
        "format": {"const": "lpv-problem/1"},
        "name": {"type": "string"},
        "parameters": {"type": "array", "items": {"$ref": "#/$defs/parameter"}},
        **{m: pm for m in MATRICES},
        "simplex_rate": {"$ref": "#/$defs/number", "minimum": 0},
        "states": signals, "disturbances": signals, "inputs": signals, "outputs": signals,
        "reference": {"type": "object"},
        "trim": {"type": "object", "additionalProperties": False, "required": ["x"],
                 "properties": {k: {"type": "array", "minItems": 1,
                                    "items": {"type": "array", "items": {"$ref": "#/$defs/number"}}}
                                for k in ("x", "u", "y")}},
    }
    def nonempty_needs(lst, mat):
        return {"if": {"required": [lst], "properties": {lst: {"minItems": 1}}}, "then": {"required": [mat]}}
    no_params = {"anyOf": [{"not": {"required": ["parameters"]}}, {"properties": {"parameters": {"maxItems": 0}}}]}
    return {
        "$schema": D2020,
        "title": "lpv-problem/1: an LPV model x' = A x + B w + Bu u, z = C x + D w + Du u",
        "$comment": "docs/formats.md is the contract; the loader (lpv/model/problem_file.cc) is the truth. "
                    "Parse strictly: no NaN/Infinity literals, no duplicate keys (the loader rejects both).",
        "type": "object",
        "additionalProperties": False,
        "required": ["format", "A"],
        "properties": props,
        "dependentRequired": {"D": ["B", "C"], "Du": ["Bu", "C"]},
        "allOf": [
            {"$comment": "A polytope (vertices) has no parameters and no affine or gridded matrix.",
             "if": {"$ref": "#/$defs/hasVertices"},
             "then": {"allOf": [{"properties": {"parameters": {"maxItems": 0}}},
                                {"not": {"$ref": "#/$defs/hasAffine"}},
                                {"not": {"$ref": "#/$defs/hasGrid"}}]}},
            {"$comment": "simplex_rate is only for polytopic models.",
             "if": {"required": ["simplex_rate"]}, "then": {"$ref": "#/$defs/hasVertices"}},
            {"$comment": "A gridded matrix needs parameters (at most 8: the interpolator's limit).",
             "if": {"$ref": "#/$defs/hasGrid"},
             "then": {"required": ["parameters"], "properties": {"parameters": {"minItems": 1, "maxItems": 8}}}},
            {"$comment": "Without parameters the only monomial is \"1\".",
             "if": no_params,
             "then": {"properties": {m: {"properties": {"affine": {"propertyNames": {"const": "1"}}}}
                                     for m in MATRICES}}},
            nonempty_needs("disturbances", "B"), nonempty_needs("inputs", "Bu"), nonempty_needs("outputs", "C"),
            {"$comment": "Trims belong to a model over parameters (one per grid point).",
             "if": {"required": ["trim"]}, "then": {"required": ["parameters"],
                                                    "properties": {"parameters": {"minItems": 1}}}},
        ],
        "$defs": {
            "number": num(),
            "matrix": {"type": "array", "minItems": 1,
                       "items": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/number"}},
                       "allOf": [{"$ref": "#/$defs/rectangular"}]},
            "rectangular": rectangular(False),
            "parameterMatrix": {
                "anyOf": [
                    {"$ref": "#/$defs/matrix"},
                    {"type": "object", "additionalProperties": False, "required": ["affine"],
                     "properties": {"affine": {
                         "type": "object", "minProperties": 1,
                         "propertyNames": {"pattern": MONOMIAL_PATTERN},
                         "additionalProperties": {"$ref": "#/$defs/matrix"},
                         "$comment": "MONOMIAL: \"1\" or parameter names joined by '*'. Every term the same size; "
                                     "known names; each monomial once (checked by the loader)."}}},
                    {"type": "object", "additionalProperties": False, "required": ["vertices"],
                     "properties": {"vertices": {"type": "array", "minItems": 2, "items": {"$ref": "#/$defs/matrix"}}}},
                    {"type": "object", "additionalProperties": False, "required": ["grid"],
                     "properties": {"grid": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/matrix"},
                                             "$comment": "one matrix per point of the parameters' grid, row-major, "
                                                         "first parameter slowest"}}},
                ]},
            "parameter": parameter_def(),
            "rate": rate_def(),
            "signals": {"type": "array", "items": {
                "type": "object", "additionalProperties": False, "required": ["name"],
                "properties": {"name": {"type": "string", "minLength": 1}, "unit": {"type": "string"}}},
                "$comment": "Names unique within the list (not expressible here); one entry per state, column of "
                            "B, column of Bu or row of C."},
            "hasVertices": has_form("vertices"),
            "hasAffine": has_form("affine"),
            "hasGrid": has_form("grid"),
        },
    }


# ---------------------------------------------------------------- lpv-gain-table/1

def gain_table_schema():
    sig = {"type": "object", "additionalProperties": False, "required": ["name", "unit"],
           "properties": {"name": {"type": "string", "minLength": 1}, "unit": {"type": "string"}}}
    return {
        "$schema": D2020,
        "title": "lpv-gain-table/1: u = u_trim(rho) - K(rho) (x - x_trim(rho)) + Kr(rho) r at grid nodes",
        "$comment": "docs/formats.md is the contract; the loader (lpv/schedule/gain_table.cc) is the truth. "
                    "Not expressible here: K is inputs x states, Kr inputs x references, x_trim one entry per "
                    "state, u_trim one per input, one node per grid point, strictly increasing points, unique names.",
        "type": "object",
        "additionalProperties": False,
        "required": ["format", "name", "version", "grid", "states", "inputs", "references", "nodes"],
        "properties": {
            "format": {"const": "lpv-gain-table/1"},
            "name": {"type": "string"},
            "version": {"type": "integer", "minimum": 1, "maximum": 2147483647,
                        "$comment": "An integer as every loader reads one: 1 and 1.0, not 1.5."},
            "grid": {"type": "array", "minItems": 1, "maxItems": 8, "items": {
                "type": "object", "additionalProperties": False, "required": ["name", "unit", "points"],
                "properties": {"name": {"type": "string", "minLength": 1}, "unit": {"type": "string"},
                               "points": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/number"}}}}},
            "states": {"type": "array", "minItems": 1, "items": sig},
            "inputs": {"type": "array", "minItems": 1, "items": sig},
            "references": {"type": "array", "items": sig},
            "nodes": {"type": "array", "minItems": 1, "items": {
                "type": "object", "additionalProperties": False, "required": ["K", "Kr", "x_trim", "u_trim"],
                "properties": {
                    "K": {"$ref": "#/$defs/matrix", "minItems": 1, "items": {"minItems": 1}},
                    "Kr": {"$ref": "#/$defs/matrix"},
                    "x_trim": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/number"}},
                    "u_trim": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/number"}}}}},
        },
        "allOf": [
            {"$comment": "No references: every Kr row is empty ([] or one [] per input).",
             "if": {"properties": {"references": {"maxItems": 0}}},
             "then": {"properties": {"nodes": {"items": {"properties": {"Kr": {"items": {"maxItems": 0}}}}}}},
             "else": {"properties": {"nodes": {"items": {"properties": {
                 "Kr": {"minItems": 1, "items": {"minItems": 1}}}}}}}},
        ],
        "$defs": {
            "number": num(),
            "matrix": {"type": "array",
                       "items": {"type": "array", "items": {"$ref": "#/$defs/number"}},
                       "allOf": [{"$ref": "#/$defs/rectangular"}]},
            "rectangular": rectangular(True),
        },
    }


# ---------------------------------------------------------------- lpv-campaign/1

METRICS = ["rms_error", "peak_error", "peak_control", "saturation_time", "recovery_time", "schedule_clamped_time",
           "envelope_clamped_time", "rate_limited_time", "holding_time", "fallback_activations", "envelope_violations"]

FAULTS = ["schedule_dropout", "schedule_stuck", "position_bias", "rate_sensor_stuck", "control_limit", "latency"]

def signal_def():
    f = {"$ref": "#/$defs/finite"}
    pos = num(exclusiveMinimum=0)
    def kind(t, required, props):
        return {"if": {"properties": {"type": {"const": t}}},
                "then": {"required": required, "properties": {"type": True, **props}, "additionalProperties": False}}
    return {
        "$comment": "A number (a constant) or an object with a \"type\" and only the keys of that type.",
        "anyOf": [
            f,
            {"type": "object", "required": ["type"],
             "properties": {"type": {"enum": ["constant", "step", "ramp", "reversal", "sine", "noisy",
                                              "lesson_schedule", "lesson_reference", "sum"]}},
             "allOf": [
                 kind("constant", ["value"], {"value": f}),
                 kind("step", ["at", "to"], {"at": f, "from": f, "to": f}),
                 kind("ramp", ["from", "to", "start", "rate"], {"from": f, "to": f, "start": f, "rate": pos}),
                 kind("reversal", ["from", "to", "start", "rate"],
                      {"from": f, "to": f, "start": f, "rate": pos, "hold": num(minimum=0)}),
                 kind("sine", ["amplitude", "frequency"], {"amplitude": f, "frequency": f, "offset": f, "phase": f}),
                 kind("noisy", ["center", "amplitude", "rate", "segment"],
                      {"center": f, "amplitude": num(minimum=0), "rate": pos, "segment": pos,
                       "duration": f, "seed": {"type": "integer", "minimum": 0, "maximum": 9007199254740992}}),
                 kind("lesson_schedule", [], {}),
                 kind("lesson_reference", [], {}),
                 kind("sum", ["terms"], {"terms": {"type": "array", "items": {"$ref": "#/$defs/signal"}}}),
             ]},
        ]}


def criteria_def():
    return {"type": "object", "propertyNames": {"enum": METRICS}, "additionalProperties": num(minimum=0),
            "$comment": "upper limits on metrics that are never negative"}


def campaign_schema():
    f = {"$ref": "#/$defs/finite"}
    sig = {"$ref": "#/$defs/signal"}
    rng = {"$ref": "#/$defs/range"}
    lesson = {"anyOf": [{"not": {"required": ["scenario"]}}, {"properties": {"scenario": {"const": "lesson"}}}]}
    schedule_model = {"anyOf": [sig, {"type": "object", "not": {"required": ["type"]},
                                      "additionalProperties": sig,
                                      "$comment": "{parameter name: signal}; parameters not named stay nominal"}]}
    run_keys = {"schedule": {}, "reference": sig, "disturbance": sig}
    return {
        "$schema": D2020,
        "title": "lpv-campaign/1: a verification campaign (transitions, Monte Carlo, faults) with pass criteria",
        "$comment": "docs/formats.md is the contract; the loader (lpv/campaign/campaign.cc) is the truth. "
                    "Not expressible here: duration >= dt, lo <= hi of ranges, the model and table files "
                    "(loaded and matched by the loader), state indices against the table's states, parameter "
                    "names of a schedule against the model's.",
        "type": "object",
        "additionalProperties": False,
        "required": ["format", "name"],
        "properties": {
            "format": {"const": "lpv-campaign/1"},
            "name": {"type": "string", "minLength": 1},
            "description": {"$comment": "free text; not read by the loader (any JSON value is accepted)"},
            "scenario": {"enum": ["lesson", "model"]},
            "nodes": {"type": "array", "minItems": 2, "items": {"type": "number", "minimum": 0, "maximum": 1},
                      "$comment": "strictly increasing (checked by the loader)"},
            "model": {"type": "string", "minLength": 1},
            "table": {"type": "string", "minLength": 1},
            "tracked_state": {"type": "integer", "minimum": 0},
            "control_limit": num(exclusiveMinimum=0),
            "conditioner": {"type": "object", "additionalProperties": False,
                            "properties": {"tau": num(exclusiveMinimum=0),
                                           "rate_limit": num(exclusiveMinimum=0)}},
            "dt": num(exclusiveMinimum=0),
            "duration": num(exclusiveMinimum=0),
            "integrator": {"enum": ["cvode", "rk4"]},
            "rtol": num(exclusiveMinimum=0, exclusiveMaximum=1, **{"$comment": "CVODE's range"}),
            "atol": num(exclusiveMinimum=0),
            "seed": {"type": "integer", "minimum": 0, "maximum": 9007199254740992},
            "recovery_tolerance": num(exclusiveMinimum=0),
            "criteria": {"$ref": "#/$defs/criteria"},
            "transitions": {"type": "array", "items": {
                "type": "object", "additionalProperties": False,
                "properties": {"name": {"type": "string"}, **run_keys}}},
            "monte_carlo": {"type": "object", "additionalProperties": False, "properties": {
                "runs": {"type": "integer", "minimum": 0, "maximum": 1000000},
                **run_keys,
                "uncertainty": {"type": "object", "additionalProperties": rng},
                "sensor_bias": rng,
                "sensor_noise": num(minimum=0),
                "delay_samples": {"anyOf": [{"type": "integer", "minimum": 0, "maximum": 1000},
                                            {"type": "array", "minItems": 2, "maxItems": 2,
                                             "items": {"type": "integer", "minimum": 0, "maximum": 1000}}]},
                "actuator_tau": {"anyOf": [num(minimum=0),
                                           {"type": "array", "minItems": 2, "maxItems": 2,
                                            "items": num(minimum=0)}]}}},
            "faults": {"type": "array", "items": {"$ref": "#/$defs/fault"}},
        },
        "allOf": [
            {"$comment": "At least one run.",
             "anyOf": [{"required": ["transitions"], "properties": {"transitions": {"minItems": 1}}},
                       {"required": ["monte_carlo"],
                        "properties": {"monte_carlo": {"required": ["runs"], "properties": {"runs": {"minimum": 1}}}}},
                       {"required": ["faults"], "properties": {"faults": {"minItems": 1}}}]},
            {"$comment": "Scenario lesson (the default): no model keys; schedules are single signals; uncertainty "
                         "a, b, g (g > 0); the loop has 2 states.",
             "if": lesson,
             "then": {
                 "not": {"anyOf": [{"required": [k]} for k in ["model", "table", "tracked_state", "control_limit",
                                                                "conditioner"]]},
                 "properties": {
                     "transitions": {"items": {"properties": {"schedule": sig}}},
                     "monte_carlo": {"properties": {
                         "schedule": sig,
                         "uncertainty": {"propertyNames": {"enum": ["a", "b", "g"]},
                                         "properties": {"g": {"$ref": "#/$defs/positiveRange"}}}}},
                     "faults": {"items": {"properties": {"state": {"maximum": 1}}}}}},
             "else": {
                 "required": ["model", "table"],
                 "not": {"required": ["nodes"]},
                 "properties": {
                     "transitions": {"items": {"properties": {"schedule": schedule_model}}},
                     "monte_carlo": {"properties": {"schedule": schedule_model}}}}},
        ],
        "$defs": {
            "finite": num(**{"$comment": "magnitude at most 1e100 (lpv/core/input_limits.h), as in every loader"}),
            "range": {"anyOf": [f,
                                {"type": "array", "minItems": 2, "maxItems": 2, "items": f}],
                      "$comment": "v (meaning [v, v]) or [lo, hi] with lo <= hi (checked by the loader)"},
            "positiveRange": {"anyOf": [{"type": "number", "exclusiveMinimum": 0},
                                        {"type": "array", "items": {"type": "number", "exclusiveMinimum": 0}}]},
            "criteria": criteria_def(),
            "signal": signal_def(),
            "fault": {
                "type": "object", "additionalProperties": False, "required": ["kind"],
                "properties": {"name": {"type": "string"}, "kind": {"enum": FAULTS},
                               "start": num(minimum=0), "duration": num(minimum=0),
                               "value": f, "state": {"type": "integer", "minimum": 0}},
                "allOf": [
                    {"$comment": "state: sensor faults only",
                     "if": {"required": ["state"]},
                     "then": {"properties": {"kind": {"enum": ["position_bias", "rate_sensor_stuck"]}}}},
                    {"if": {"properties": {"kind": {"const": "control_limit"}}},
                     "then": {"required": ["value"], "properties": {"value": {"exclusiveMinimum": 0}}}},
                    {"if": {"properties": {"kind": {"const": "latency"}}},
                     "then": {"properties": {"value": {"type": "integer", "minimum": 0, "maximum": 1000}}}},
                ]},
        },
    }


# ---------------------------------------------------------------- lpv-campaign-results/1

def results_schema():
    metric = {"type": "number"}
    return {
        "$schema": D2020,
        "title": "lpv-campaign-results/1: the runs of a campaign or shard (lpv campaign --out; lpv campaign merge)",
        "$comment": "docs/formats.md is the contract; the reader (MergeResults, lpv/campaign/campaign_result.cc) "
                    "is the truth; unknown keys are ignored.",
        "type": "object",
        "required": ["format", "runs"],
        "allOf": [{"$comment": "runs_total defaults to 0, and every run index must be below it",
                   "if": {"properties": {"runs": {"minItems": 1}}}, "then": {"required": ["runs_total"]}}],
        "properties": {
            "format": {"const": "lpv-campaign-results/1"},
            "campaign": {"type": "string"},
            "runs_total": {"type": "integer", "minimum": 0},
            "criteria": criteria_def(),
            "shard": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "integer", "minimum": 0}},
            "runs": {"type": "array", "items": {
                "type": "object",
                "required": ["index", "name", "kind", "completed", "status", "passed", "failures", "metrics"],
                "properties": {
                    "index": {"type": "integer", "minimum": 0},
                    "name": {"type": "string"},
                    "kind": {"type": "string", "$comment": "lpv writes transition, monte_carlo or fault"},
                    "completed": {"type": "boolean"},
                    "status": {"type": "string"},
                    "passed": {"type": "boolean"},
                    "failures": {"type": "array", "items": {"type": "string"}},
                    "metrics": {"type": "object", "required": METRICS,
                                "properties": {m: metric for m in METRICS}}}}},
        },
    }


# ---------------------------------------------------------------- lpv-nonlinear/1

EXPR = "^[ \\t\\n\\r\\f\\v]*[A-Za-z0-9_.+*/^()-][A-Za-z0-9_.+*/^() \\t\\n\\r\\f\\v-]*$"

N_STATES = 255

def same_length_as_states():
    """anyOf branches: f as long as states (enumerated up to N_STATES_ENUMERATED)."""
    same_len = [{"properties": {"states": {"minItems": k, "maxItems": k}, "f": {"minItems": k, "maxItems": k}}}
                for k in range(1, N_STATES_ENUMERATED + 1)]
    same_len.append({"properties": {"states": {"minItems": N_STATES_ENUMERATED + 1},
                                    "f": {"minItems": N_STATES_ENUMERATED + 1}}})
    return same_len


def nonlinear_schema():
    names = {"type": "array", "uniqueItems": True, "items": {"type": "string", "minLength": 1}}
    same_len = same_length_as_states()
    return {
        "$schema": D2020,
        "title": "lpv-nonlinear/1: x' = f(x, rho[, u]) in deviation coordinates",
        "$comment": "docs/formats.md is the contract; the loader (lpv/falsify/nonlinear_problem_file.cc) is the "
                    "truth. Not expressible here: names unique across states, parameters, inputs and constants; "
                    "expressions that parse and use known names; f(0, rho, 0) = 0; at most 256 names in all.",
        "type": "object",
        "additionalProperties": False,
        "required": ["format", "parameters", "states", "f"],
        "properties": {
            "format": {"const": "lpv-nonlinear/1"},
            "name": {"type": "string"},
            "parameters": {"type": "array", "minItems": 1, "maxItems": 16, "items": {"$ref": "#/$defs/parameter"}},
            "states": dict(names, minItems=1, maxItems=N_STATES),
            "inputs": names,
            "constants": {"type": "object", "propertyNames": {"minLength": 1},
                          "additionalProperties": {"$ref": "#/$defs/number"}},
            "f": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/expression"}},
            "reference": {"type": "object"},
        },
        "allOf": [{"$comment": f"one expression per state (lengths enumerated up to {N_STATES_ENUMERATED} states)",
                   "anyOf": same_len}],
        "$defs": {
            "number": num(),
            "parameter": parameter_def(),
            "rate": rate_def(),
            "expression": {"type": "string", "pattern": EXPR,
                           "$comment": "the grammar of lpv/core/expression.h: numbers, names, + - * / ^, "
                                       "parentheses, sqrt exp log sin cos, pi; only these characters and ASCII "
                                       "whitespace, at least one non-blank"},
        },
    }


# ---------------------------------------------------------------- lpv-plant/1

PLANT_EXPR = "^[ \\t\\n\\r\\f\\v]*[A-Za-z0-9_.+*/^(),-][A-Za-z0-9_.+*/^(), \\t\\n\\r\\f\\v-]*$"


def plant_schema():
    name = {"type": "string", "minLength": 1}
    variable = {"type": "object", "additionalProperties": False, "required": ["name"],
                "properties": {"name": name, "unit": {"type": "string"}, "min": {"$ref": "#/$defs/number"},
                               "max": {"$ref": "#/$defs/number"}}}
    nested = {"type": "array", "minItems": 2,
              "items": {"anyOf": [{"$ref": "#/$defs/number"}, {"$ref": "#/$defs/values"}]}}
    table = {"type": "object", "additionalProperties": False, "required": ["breakpoints", "values"],
             "properties": {
                 "breakpoints": {"type": "array", "minItems": 1, "maxItems": 3,
                                 "items": {"type": "array", "minItems": 2, "items": {"$ref": "#/$defs/number"}}},
                 "values": {"$ref": "#/$defs/values"},
                 "extrapolation": {"enum": ["linear", "clamp"]},
                 "arguments": {"type": "array", "minItems": 1, "maxItems": 3, "items": {"type": "string"}},
                 "source": {"type": "string"}}}
    same_len = same_length_as_states()
    return {
        "$schema": D2020,
        "title": "lpv-plant/1: x' = f(x, u, rho), y = h(x, u, rho) with units, limits and lookup tables",
        "$comment": "docs/formats.md is the contract; the loader (lpv/model/plant_file.cc) is the truth. Not "
                    "expressible here: one namespace for all names; min <= max; increasing breakpoints and "
                    "values shaped like them; expressions that parse, use known names and call tables with "
                    "their number of arguments; definitions using only earlier ones.",
        "type": "object",
        "additionalProperties": False,
        "required": ["format", "states", "f"],
        "properties": {
            "format": {"const": "lpv-plant/1"},
            "name": {"type": "string"},
            "parameters": {"type": "array", "items": {"$ref": "#/$defs/parameter"}},
            "states": {"type": "array", "minItems": 1, "items": variable},
            "inputs": {"type": "array", "items": variable},
            "constants": {"type": "object", "propertyNames": {"minLength": 1},
                          "additionalProperties": {"$ref": "#/$defs/number"}},
            "tables": {"type": "object", "propertyNames": {"minLength": 1}, "additionalProperties": table},
            "definitions": {"type": "array", "items": {
                "type": "object", "additionalProperties": False, "required": ["name", "value"],
                "properties": {"name": name, "unit": {"type": "string"}, "value": {"$ref": "#/$defs/expression"}}}},
            "f": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/expression"}},
            "outputs": {"type": "array", "items": {
                "type": "object", "additionalProperties": False, "required": ["name", "value"],
                "properties": {"name": name, "unit": {"type": "string"}, "value": {"$ref": "#/$defs/expression"}}}},
            "trim": {"type": "object", "additionalProperties": False, "properties": {
                "conditions": {"type": "array", "items": {"type": "string", "pattern": "^[^=<>]*(=|<=|>=)[^=<>]*$"}},
                "objective": {"$ref": "#/$defs/expression"},
                "initial": {"type": "object", "additionalProperties": {"$ref": "#/$defs/number"}}}},
        },
        "allOf": [{"$comment": f"one expression per state (lengths enumerated up to {N_STATES_ENUMERATED} states)",
                   "anyOf": same_len}],
        "$defs": {
            "number": num(),
            "parameter": parameter_def(),
            "rate": rate_def(),
            "values": nested,
            "expression": {"type": "string", "pattern": PLANT_EXPR,
                           "$comment": "the grammar of lpv/core/expression.h with table calls: numbers, names, "
                                       "+ - * / ^, parentheses, commas between a table's arguments"},
        },
    }


# ---------------------------------------------------------------- lpv-evidence/1

def evidence_schema():
    n = {"type": "number"}
    matrix = {"$ref": "#/$defs/matrix"}
    basis_props = {
        "basis": {"type": "array", "minItems": 1,
                  "items": {"type": "array", "items": {"type": "integer", "minimum": 0}}},
        "functions": {"type": "array", "items": {"type": "string"}},
        "mix": matrix, "shift": {"type": "array", "items": n},
        "P_user_form": {"type": "array", "items": matrix},
        "offset": {"type": "array", "items": n},
        "scale": {"type": "array", "items": {"type": "number", "exclusiveMinimum": 0}},
    }
    return {
        "$schema": D2020,
        "title": "lpv-evidence/1: evidence.json of an evidence package (lpv certify/synthesize --evidence DIR; "
                 "lpv verify DIR)",
        "$comment": "docs/formats.md is the contract; the reader (ReadEvidence and RecheckEvidence, "
                    "lpv/analysis/evidence.cc, and lpv/cli/verify_command.cc) is the truth; unknown keys are "
                    "ignored. Checksums and the certificate are re-checked by lpv verify, not here.",
        "type": "object",
        "required": ["format", "files", "subject", "parameters", "polytope_vertices", "axes", "settings", "result"],
        "properties": {
            "format": {"const": "lpv-evidence/1"},
            "created_utc": {"type": "string", "pattern": "^[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}Z$"},
            "command": {"type": "string"},
            "versions": {"type": "object", "additionalProperties": {"type": "string"}},
            "files": {"type": "array", "items": {
                "type": "object", "required": ["name", "sha256"],
                "properties": {"name": {"type": "string", "pattern": "^(?!.*\\.\\.)[^/]+$"},
                               "sha256": {"type": "string", "pattern": "^[0-9a-f]{64}$"},
                               "bytes": {"type": "integer", "minimum": 0}}}},
            "subject": {"enum": ["file", "file+table", "lesson"]},
            "subject_data": {"type": "object"},
            "parameters": {"type": "array", "items": {
                "type": "object", "required": ["name", "unit", "min", "max", "nominal", "rate", "grid"],
                "properties": {
                    "name": {"type": "string", "pattern": NAME_PATTERN, "not": {"const": "1"}},
                    "unit": {"type": "string"}, "min": n, "max": n, "nominal": n,
                    "rate": {"anyOf": [{"const": "unbounded"}, {"const": 0},
                                       {"type": "array", "minItems": 2, "maxItems": 2,
                                        "prefixItems": [{"type": "number", "maximum": 0},
                                                        {"type": "number", "minimum": 0}]}]},
                    "grid": {"type": "array", "items": n}}}},
            "polytope_vertices": {"type": "integer", "minimum": 0},
            "settings": {"type": "object", "properties": {
                "max_cells": {"type": "integer", "minimum": 1},
                "margin_fraction": {"type": "number", "minimum": 0, "exclusiveMaximum": 1},
                "polya_order": {"type": "integer", "minimum": 0, "maximum": 12}}},
            "axes": {"type": "array", "items": {"type": "array", "items": n}},
            "samples": {"type": "array", "items": {"type": "array", "items": n}},
            "result": {
                "type": "object", "required": ["verdict", "guarantee", "margin", "decay"],
                "properties": {
                    "verdict": {"enum": ["feasible", "infeasible", "unknown"]},
                    "guarantee": {"enum": ["whole-set (cell refinement)", "whole-set (vertex convexity)",
                                           "whole-set (Polya coefficients)",
                                           "whole-set (Bernstein coefficients on the box)", "sample points only",
                                           "none"]},
                    "margin": n, "decay": n,
                    "scaling": {"type": "object", "required": ["time_scale", "state_scale"],
                                "properties": {"time_scale": {"type": "number", "exclusiveMinimum": 0},
                                               "state_scale": {"type": "array",
                                                               "items": {"type": "number", "exclusiveMinimum": 0}},
                                               "reference_rate": n}},
                    "certificate": {
                        "type": "object", "required": ["basis", "offset", "scale", "P"],
                        "properties": {**basis_props,
                                       "P": {"type": "array", "items": matrix},
                                       "rate_slack": {"type": "object", "required": ["nu", "Q", "Z", "X"],
                                                      "properties": {"nu": n,
                                                                     "Q": {"type": "array", "items": matrix},
                                                                     "Z": {"type": "array", "items": matrix},
                                                                     "X": {"type": "array", "items": {
                                                                         "type": "array", "items": matrix}}}}},
                        "dependentRequired": {"mix": ["shift"]}},
                    "infeasibility_radius": {"type": ["number", "null"]},
                    "infeasibility_certificate": {
                        "type": "object", "required": ["basis", "offset", "scale", "Z"],
                        "properties": {**basis_props, "Z": {"type": "array", "items": matrix}},
                        "dependentRequired": {"mix": ["shift"]}},
                },
                "allOf": [
                    {"if": {"properties": {"verdict": {"const": "feasible"}}}, "then": {"required": ["certificate"]}},
                    {"if": {"required": ["infeasibility_certificate"],
                            "properties": {"verdict": {"const": "infeasible"}}},
                     "then": {"required": ["infeasibility_radius"]}},
                ]},
        },
        "allOf": [
            {"$comment": "the lesson's table: the nodes and the rate bound it was certified at",
             "if": {"properties": {"subject": {"const": "lesson"}}},
             "then": {"required": ["subject_data"],
                      "properties": {"subject_data": {"required": ["nodes", "rate"],
                                                      "properties": {"nodes": {"type": "array", "items": n},
                                                                     "rate": n}}}}},
            {"$comment": "an infeasibility certificate is re-checked at the recorded samples",
             "if": {"properties": {"result": {"required": ["infeasibility_certificate"],
                                              "properties": {"verdict": {"const": "infeasible"}}}}},
             "then": {"required": ["samples"]}},
        ],
        "$defs": {
            "matrix": {"type": "array", "minItems": 1,
                       "items": {"type": "array", "items": {"type": "number"}},
                       "allOf": [{"$ref": "#/$defs/rectangular"}]},
            "rectangular": rectangular(True),
        },
    }


# ---------------------------------------------------------------- compact JSON writer

def dump(v, indent=0, width=110):
    s = json.dumps(v, ensure_ascii=False)
    if len(s) + indent <= width or not isinstance(v, (dict, list)) or not v:
        return s
    pad = " " * (indent + 2)
    if isinstance(v, dict):
        items = [pad + json.dumps(k, ensure_ascii=False) + ": " + dump(x, indent + 2, width) for k, x in v.items()]
        return "{\n" + ",\n".join(items) + "\n" + " " * indent + "}"
    # lists of small items: pack several per line
    parts = [dump(x, indent + 2, width) for x in v]
    if all("\n" not in p for p in parts):
        lines, cur = [], ""
        for p in parts:
            if cur and len(pad) + len(cur) + len(p) + 2 > width:
                lines.append(cur + ","); cur = p
            else:
                cur = p if not cur else cur + ", " + p
        lines.append(cur)
        return "[\n" + "\n".join(pad + l for l in lines) + "\n" + " " * indent + "]"
    return "[\n" + ",\n".join(pad + p for p in parts) + "\n" + " " * indent + "]"


def schemas():
    """File name -> schema text."""
    out = {}
    for name, schema in [("lpv-problem-1", problem_schema()), ("lpv-gain-table-1", gain_table_schema()),
                         ("lpv-campaign-1", campaign_schema()), ("lpv-campaign-results-1", results_schema()),
                         ("lpv-nonlinear-1", nonlinear_schema()), ("lpv-plant-1", plant_schema()),
                         ("lpv-evidence-1", evidence_schema())]:
        text = dump(schema) + "\n"
        assert json.loads(text) == schema
        out[name + ".schema.json"] = text
    return out


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    out = argv[1] if len(argv) > 1 else os.path.join(here, "..", "..", "docs", "schemas")
    os.makedirs(out, exist_ok=True)
    for name, text in schemas().items():
        with open(os.path.join(out, name), "w", encoding="utf-8") as f:
            f.write(text)
        print(f"wrote {os.path.join(out, name)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
