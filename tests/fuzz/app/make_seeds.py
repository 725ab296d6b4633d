#!/usr/bin/python3
"""Writes the seed inputs of the app's fuzz targets into tests/fuzz/corpus/fuzz_app_*/seed_*.

Small valid inputs of every format (so the fuzzer starts from the parsers' accepting paths) and
a few damaged ones; the formats are those of docs/spd_app.md and docs/mpe.md (config keys,
checkpoint MANIFEST with FNV-1a hashes, parameter tables and optimiser states, STATE.json,
ACTIONS.csv, metrics.csv). Regression inputs the fuzzer found are kept beside them as
regression_* (not written here).   /usr/bin/python3 tests/fuzz/app/make_seeds.py
"""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "..", "corpus")
CUT = b"\n====\n"


def write(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "seed_" + name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def fnv1a(data):
    h = 14695981039346656037
    for c in data:
        h ^= c
        h = (h * 1099511628211) % (1 << 64)
    return h


def table(params, arrays):  # a parameter table: u64 count, per parameter name, shape, arrays
    out = struct.pack("<Q", len(params))
    for name, rows, cols in params:
        out += struct.pack("<I", len(name)) + name.encode() + struct.pack("<QQ", rows, cols)
        for a in range(arrays):
            out += struct.pack("<%df" % (rows * cols), *[0.25 * (a + 1) * k for k in range(rows * cols)])
    return out


PARAMS = [("w", 2, 3), ("b", 3, 1)]  # what fuzz_app_checkpoint.cpp reads blobs into
params_blob = b"SPDPARAM" + struct.pack("<I", 1) + table(PARAMS, 1)
adam_blob = b"SPDADAM_" + struct.pack("<Iq", 1, 7) + table(PARAMS, 2)
rmsprop_blob = b"SPDRMSP_" + struct.pack("<I", 1) + table(PARAMS, 1)


def manifest(step, blobs):
    text = "spd_app checkpoint v1\nstep %d\n" % step
    for name, data in blobs:
        text += "blob %s %d %016x\n" % (name, len(data), fnv1a(data))
    return (text + "end\n").encode()


def checkpoint(latest, m2, a2, b2, m1, a1):
    return CUT.join([latest, m2, a2, b2, m1, a1])


# Configuration: first byte '0' TOML, '1' JSON, '2' key=value lines.
write("fuzz_app_config", "toml", "0[run]\nseed = 3\nt_max = 4000\n[qmix]\nrnn_hidden_dim = 16\nbatch_size = 8\n"
      "[env]\nname = \"mpe_tag\"\npreset = \"spd\"\n")
write("fuzz_app_config", "toml_dotted", "0run.seed = 2\nmpe.num_prey = 2\nmpe.prey_control = \"scripted\"\n"
      "football.right_difficulty = 0.05\n")
write("fuzz_app_config", "json", '1{"run": {"seed": 5, "threads": 1}, "football.map_style": 3, '
      '"env": {"name": "football"}}')
write("fuzz_app_config", "overrides", "2run.seed=9\nqmix.rnn_hidden_dim=32\nmpe.observe_velocities=true\n"
      "run.name=x\nfootball.win_reward=1e3\n")
write("fuzz_app_config", "toml_bad", "0[run\nseed = \n")
write("fuzz_app_config", "json_bad", '1{"run": {"seed": -1}, "nope": 1}')

# Checkpoints: latest, step_2 (MANIFEST, a.bin, b.bin), step_1 (MANIFEST, a.bin).
m2 = manifest(2, [("a.bin", params_blob), ("b.bin", adam_blob)])
m1 = manifest(1, [("a.bin", rmsprop_blob)])
write("fuzz_app_checkpoint", "valid", checkpoint(b"step_2\n", m2, params_blob, adam_blob, m1, rmsprop_blob))
write("fuzz_app_checkpoint", "newest_truncated",
      checkpoint(b"step_2\n", m2, params_blob[:-3], adam_blob, m1, rmsprop_blob))
write("fuzz_app_checkpoint", "newest_bad_manifest",
      checkpoint(b"step_2\n", m2.replace(b"end\n", b""), params_blob, adam_blob, m1, rmsprop_blob))
write("fuzz_app_checkpoint", "both_bad", checkpoint(b"", b"x", b"", b"", m1[:20], b""))

# Replay: first byte num_prey (its value mod 4), then STATE.json, then ACTIONS.csv.
state = ('{"agents": [{"pos": [0.1, -0.2], "vel": [0, 0]}, {"pos": [0.5, 0.5], "vel": [0.1, 0]}, '
         '{"pos": [-0.4, 0.3], "vel": [0, 0.2]}, {"pos": [0.0, 0.9], "vel": [0, 0]}], '
         '"landmarks": [{"pos": [0.2, 0.2]}]}')
write("fuzz_app_replay", "tag", "\x01" + state + "\n====\n" +
      "adversary_0,adversary_1,adversary_2,agent_0\n0,1,2,3\n4,4,4,4\n\n1,1,1,1\n")
write("fuzz_app_replay", "two_prey", "\x02" + state + "\n====\n2,2,3,3\n0,0,0,0\n")
write("fuzz_app_replay", "bad_action", "\x01" + state + "\n====\n0,1,2,7\n")

# Metrics CSV as MetricsWriter writes it.
write("fuzz_app_csv", "metrics", "step,test_return_mean,loss,wall_s\n0,,,0.1\n2000,1.5,0.25,1.2\n"
      "4000,2.75,0.125,2.5\n6000,nan,inf,3\n")
write("fuzz_app_csv", "ragged", "step,a\n1,2\n3\n")
write("fuzz_app_csv", "unfinished", "step,a\n1,2\n3,4")
