#!/usr/bin/python3
"""granfv's hostile-input corpus (docs/robustness.md): scenes, meshes, .geo scripts, checkpoints,
command lines and output folders as a hostile user would give them. Every case asserts the exit
code, a part of the message and the files: nothing written (the output folder absent, or an
existing folder exactly as it was) and no file created outside it.

Usage: hostile.py GRANFV SOURCE_DIR [-k SUBSTRING] [-v]
"""
import fcntl
import math
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

GRANFV, SRC = sys.argv[1], os.path.abspath(sys.argv[2])
ONLY = sys.argv[sys.argv.index("-k") + 1] if "-k" in sys.argv else ""
VERBOSE = "-v" in sys.argv
WORK = tempfile.mkdtemp(prefix="granfv-hostile-")
MARK = os.path.join(WORK, "pwned")  # a file no case may create

# A small scene on a coarse plain chute, from a .msh (most cases need no meshing).
MESH = os.path.join(WORK, "plain.msh")
subprocess.run([GRANFV, "mesh", f"{SRC}/geo/chute_plain.geo", "-o", MESH, "-setnumber", "size_far", "0.1"],
               check=True, capture_output=True)
BASE = f"""name = "base"
[mesh]
file = "{MESH}"
[chute]
x_start = 0.0
segments = [{{ kind = "plane", length = 3.0, angle = 30.0 }}]
[model]
kind = "dry"
basal_friction_angle = 20.0
gravity = 9.81
[initial]
kind = "spherical_cap"
center = [0.3, 0.0]
radius = 0.2
offset = 0.15
velocity = [0.0, 0.0]
[time]
end = 0.05
output_interval = 0.05
output_times = [0.02]
max_steps = 100000
min_time_step = 1e-10
[numerics]
cfl = 0.45
dry_depth = 1e-5
desingularisation_depth = 1e-5
speed_limit_depth = 1e-4
max_speed = 1000.0
[output]
at_rest_depth = 1e-3
at_rest_speed = 1e-3
front_depth = 1e-3
checkpoint_interval = 1
probes = [{{ name = "p1", x = 0.3, y = 0.0 }}]
"""
GEO_BASE = open(f"{SRC}/tests/bad_inputs/named_sides.geo").read().replace('"sides"', '"wall"')

cases = []  # (id, args, expected code, message part, check, setup)
counter = [0]


def new_dir(tag):
    counter[0] += 1
    d = os.path.join(WORK, f"c{counter[0]:03d}_{tag}")
    os.makedirs(d)
    return d


def write(path, text, mode="w"):
    with open(path, mode) as f:
        f.write(text)
    return path


def case(name, args, code, message, out=None, check=None, setup=None, timeout=60):
    cases.append(dict(name=name, args=args, code=code, message=message, out=out, check=check, setup=setup,
                      timeout=timeout))


def scene_with(old, new, tag, count=1):
    text = BASE.replace(old, new, count)
    assert text != BASE or old == new, f"{old!r} not in the base scene"
    d = new_dir(tag)
    return write(os.path.join(d, "scene.toml"), text), os.path.join(d, "out")


def run(scene, out, *extra):
    return ["run", scene, "--out", out, "--quiet", *extra]


# ---- 1. names that become paths, XML and CSV ---------------------------------------------------
for i, bad in enumerate(["../escape", "/tmp/abs_escape", "a/b", "", ".hidden", "-dash", 'q\\"uote', "a&b", "a<b",
                         "sp ace", "x" * 101, "tab\\t", "caf\\u00e9", "new\\nline", "a;b", "..", "*"]):
    s, o = scene_with('name = "base"', f'name = "{bad}"', f"name{i}")
    case(f"scene name {bad!r}", run(s, o), 2, "name:", out=o)
for i, bad in enumerate(["a,b", "", "a b", 'q\\"', "x" * 101, "../p"]):
    s, o = scene_with('name = "p1"', f'name = "{bad}"', f"probe{i}")
    case(f"probe name {bad!r}", run(s, o), 2, "name:", out=o)
# a mesh file name the system refuses to look up (longer than a file name may be; found by fuzz_scene)
s, o = scene_with('file = "{MESH}"'.replace("{MESH}", MESH), 'file = "' + "m" * 300 + '.geo"', "mesh_name_too_long")
case("mesh file name too long", run(s, o), 2, "cannot be looked up", out=o)
s, o = scene_with('probes = [{ name = "p1", x = 0.3, y = 0.0 }]',
                  'probes = [{ name = "p1", x = 0.3, y = 0.0 }, { name = "p1", x = 0.4, y = 0.0 }]', "probe_dup")
case("two probes of one name", run(s, o), 2, "earlier probe", out=o)

# ---- 2. numbers that are not finite, or too many outputs ------------------------------------------
numeric = ["x_start = 0.0", "length = 3.0", "angle = 30.0", "basal_friction_angle = 20.0", "gravity = 9.81",
           "radius = 0.2", "offset = 0.15", "end = 0.05", "output_interval = 0.05", "max_steps = 100000",
           "min_time_step = 1e-10", "cfl = 0.45", "dry_depth = 1e-5", "desingularisation_depth = 1e-5",
           "speed_limit_depth = 1e-4", "max_speed = 1000.0", "at_rest_depth = 1e-3", "at_rest_speed = 1e-3",
           "front_depth = 1e-3", "checkpoint_interval = 1", "x = 0.3", "y = 0.0"]
for entry in numeric:
    key = entry.split(" = ")[0]
    for value in ["nan", "inf", "-inf"]:
        s, o = scene_with(entry, f"{key} = {value}", f"{key}_{value}")
        case(f"{key} = {value}", run(s, o), 2, f"{key}: expected a finite number", out=o)
arrays = [("center = [0.3, 0.0]", "center = [nan, 0.0]"), ("center = [0.3, 0.0]", "center = [0.3, inf]"),
          ("velocity = [0.0, 0.0]", "velocity = [nan, 0.0]"), ("velocity = [0.0, 0.0]", "velocity = [0.0, -inf]"),
          ("output_times = [0.02]", "output_times = [nan]"), ("output_times = [0.02]", "output_times = [inf]")]
for old, new in arrays:
    s, o = scene_with(old, new, new.split(" ")[0])
    case(new, run(s, o), 2, "finite", out=o)
s, o = scene_with("""kind = "spherical_cap"
center = [0.3, 0.0]
radius = 0.2
offset = 0.15""", """kind = "profile"
points = [[0.0, 0.1], [nan, 0.1]]""", "profile_nan")
case("profile point nan", run(s, o), 2, "finite", out=o)
s, o = scene_with("output_interval = 0.05", "output_interval = 1e-12", "outputs_many")
case("output_interval asks for 5e10 outputs", run(s, o), 2, "more than 100000", out=o)
s, o = scene_with("end = 0.05", "end = 1e300", "end_huge")
case("end = 1e300 with output_interval 0.05", run(s, o), 2, "more than 100000", out=o)

# ---- 3. .geo scripts that run commands, write, read or end the process ---------------------------
commands = {
    "System": f'System "touch {MARK}";', "SystemCall": f'SystemCall "touch {MARK}";',
    "NonBlockingSystemCall": f'NonBlockingSystemCall "touch {MARK}";', "OnelabRun": f'OnelabRun("x", "touch {MARK}");',
    "Exit": "Exit;", "Abort": "Abort;", "Save": f'Save "{MARK}.msh";', "Print": f'Print "{MARK}.png";',
    "CreateDir": f'CreateDir "{MARK}_dir";', "DeleteFile": f'DeleteFile "{MARK}";',
    "RenameFile": f'RenameFile "{MESH}", "{MARK}";', "Sleep": "Sleep 1000;", "Merge": 'Merge "/etc/hostname";',
    "ShapeFromFile": 'v() = ShapeFromFile("/etc/hostname");', "Plugin": "Plugin(Skin).Run;",
    "Solver": f'Solver.Executable0 = "touch {MARK}";',
}
for word, line in commands.items():
    d = new_dir(f"geo_{word}")
    geo = write(os.path.join(d, "evil.geo"), line + "\n" + GEO_BASE)
    case(f"mesh: .geo with {word}", ["mesh", geo, "-o", os.path.join(d, "out", "m.msh")], 2, f"command {word}",
         out=os.path.join(d, "out"))
for tag, line, part in [("printf", f'Printf("x") > "{MARK}";', "Printf with >"),
                        ("printf_append", f'Printf("x") >> "{MARK}";', "Printf with >"),
                        ("include_abs", 'Include "/etc/passwd";', "lies outside"),
                        ("include_up", 'Include "../../../../etc/passwd";', "lies outside"),
                        ("include_expr", 'Include StrCat("/etc/", "passwd");', "one literal string"),
                        ("comment_hides_nothing", f'/* */ System "touch {MARK}"; // x', "command System"),
                        ("multiline_comment", f'/* a\n b */\nExit;', "line 3")]:
    d = new_dir(f"geo_{tag}")
    geo = write(os.path.join(d, "evil.geo"), line + "\n" + GEO_BASE)
    case(f"mesh: .geo with {tag}", ["mesh", geo, "-o", os.path.join(d, "out", "m.msh")], 2, part,
         out=os.path.join(d, "out"))
# an Include inside the folder that itself runs a command
d = new_dir("geo_nested")
os.makedirs(os.path.join(d, "lib"))
write(os.path.join(d, "lib", "evil.geo"), f'System "touch {MARK}";\n')
geo = write(os.path.join(d, "top.geo"), 'Include "lib/evil.geo";\n' + GEO_BASE)
case("mesh: an included file runs System", ["mesh", geo, "-o", os.path.join(d, "out", "m.msh")], 2, "lib/evil.geo",
     out=os.path.join(d, "out"))
case("info: .geo with System", ["info", geo], 2, "command System")
d = new_dir("geo_run")
geo = write(os.path.join(d, "evil.geo"), f'System "touch {MARK}";\n' + GEO_BASE)
s = write(os.path.join(d, "scene.toml"), BASE.replace(MESH, geo))
case("run: scene's .geo runs System", run(s, os.path.join(d, "out")), 2, "command System", out=os.path.join(d, "out"))
d = new_dir("geo_run_exit")
geo = write(os.path.join(d, "evil.geo"), "Exit;\n" + GEO_BASE)
s = write(os.path.join(d, "scene.toml"), BASE.replace(MESH, geo))
case("run: scene's .geo has Exit", run(s, os.path.join(d, "out")), 2, "command Exit", out=os.path.join(d, "out"))
case("run: --trust-geo and Exit: no mesh", run(s, os.path.join(d, "out2"), "--trust-geo"), 2, "ended without a mesh",
     out=os.path.join(d, "out2"))

# ---- 4. hangs: endless files, endless loops, endless meshing, huge meshes ------------------------
d = new_dir("endless")
os.symlink("/dev/zero", os.path.join(d, "zero.msh"))
os.symlink("/dev/zero", os.path.join(d, "zero.geo"))
os.symlink("/dev/zero", os.path.join(d, "zero.toml"))
os.symlink("/dev/zero", os.path.join(d, "zero.ckpt"))
os.mkfifo(os.path.join(d, "fifo.toml"))
case("info: a .msh that is /dev/zero", ["info", os.path.join(d, "zero.msh")], 2, "not a regular file")
case("mesh: a .geo that is /dev/zero", ["mesh", os.path.join(d, "zero.geo"), "-o", os.path.join(d, "o", "m.msh")], 2,
     "not a regular file", out=os.path.join(d, "o"))
case("run: a scene that is /dev/zero", run(os.path.join(d, "zero.toml"), os.path.join(d, "o")), 2, "not a regular file",
     out=os.path.join(d, "o"))
case("run: a scene that is a FIFO", run(os.path.join(d, "fifo.toml"), os.path.join(d, "o")), 2, "not a regular file",
     out=os.path.join(d, "o"))
s = write(os.path.join(d, "zero_mesh.toml"), BASE.replace(MESH, os.path.join(d, "zero.msh")))
case("run: the scene's mesh is /dev/zero", run(s, os.path.join(d, "o")), 2, "not a regular file", out=os.path.join(d, "o"))
case("run: --restart /dev/zero", run(write(os.path.join(d, "ok.toml"), BASE), os.path.join(d, "o"), "--restart",
                                         os.path.join(d, "zero.ckpt")), 2, "not a regular file", out=os.path.join(d, "o"))
d = new_dir("loop")
geo = write(os.path.join(d, "loop.geo"), "For i In {1:1e15}\nEndFor\n" + GEO_BASE)
case("mesh: a loop of 1e15 iterations", ["mesh", geo, "-o", os.path.join(d, "o", "m.msh"), "--mesh-time-limit", "2"], 2,
     "longer than the limit of 2 s", out=os.path.join(d, "o"))
s = write(os.path.join(d, "scene.toml"), BASE.replace(MESH, geo))
case("run: a loop of 1e15 iterations", run(s, os.path.join(d, "o"), "--mesh-time-limit", "2"), 2, "longer than the limit",
     out=os.path.join(d, "o"))
d = new_dir("tiny")
s = write(os.path.join(d, "scene.toml"), BASE.replace(MESH, f"{SRC}/geo/chute_plain.geo"))
case("run: size_far = 1e-4 asks for 5e8 triangles: refused on the estimate, within a second",
     run(s, os.path.join(d, "o"), "-setnumber", "size_far", "1e-4", "--mesh-time-limit", "3"), 2,
     "its sizes ask for about", out=os.path.join(d, "o"), timeout=3)
case("run: --max-triangles 10", run(s, os.path.join(d, "o"), "-setnumber", "size_far", "0.1", "--max-triangles", "10"), 2,
     "more than the limit of 10", out=os.path.join(d, "o"))
case("mesh: a negative mesh size", ["mesh", f"{SRC}/geo/chute_plain.geo", "-o", os.path.join(d, "o", "m.msh"),
                                    "-setnumber", "size_far", "-1"], 2, "chute_plain.geo", out=os.path.join(d, "o"))
case("mesh: a mesh size of nan", ["mesh", f"{SRC}/geo/chute_plain.geo", "-o", os.path.join(d, "o", "m.msh"),
                                  "-setnumber", "size_far", "nan"], 2, "finite", out=os.path.join(d, "o"))

# ---- 5. checkpoints: directories, garbage, crafted with a valid checksum -------------------------
d = new_dir("ckpt")
ok_scene = write(os.path.join(d, "scene.toml"), BASE.replace("end = 0.05", "end = 0.08"))
good_out = os.path.join(d, "good")
short = write(os.path.join(d, "short.toml"), BASE)
subprocess.run([GRANFV, *run(short, good_out)], check=True, capture_output=True)
good = open(os.path.join(good_out, "base.ckpt"), "rb").read()


def fnv(data):
    h = 1469598103934665603
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def craft(tag, change):
    body = bytearray(good[:-8])
    change(body)
    path = os.path.join(d, f"{tag}.ckpt")
    with open(path, "wb") as f:
        f.write(bytes(body) + struct.pack("<Q", fnv(body)))
    return path


def restart_case(name, ckpt, message, scene=ok_scene):
    out = os.path.join(d, "run_" + name.replace(" ", "_"))
    shutil.copytree(good_out, out)  # the checkpoint's outputs are there; the folder must stay as it is
    case(f"restart: {name}", run(scene, out, "--restart", ckpt), 2, message, out=out)


HEAD = 8 + 4 * 8  # magic, hash, n_cells, n_cons, n_peaks (GRANFVC4, src/io/checkpoint.cpp)
n_cells = struct.unpack_from("<Q", good, 16)[0]
state_at = HEAD + 6 * 8  # time, outflow, steps, cell_steps, next, written; then the cells' records
restart_case("a directory", d, "is a directory")
restart_case("not a checkpoint", write(os.path.join(d, "text.ckpt"), "hello"), "not a granfv checkpoint")
restart_case("truncated", write(os.path.join(d, "trunc.ckpt"), good[:len(good) // 2], "wb"), "checksum")
restart_case("one byte flipped", write(os.path.join(d, "flip.ckpt"), good[:100] + bytes([good[100] ^ 1]) + good[101:],
                                       "wb"), "checksum")
restart_case("time nan", craft("time_nan", lambda b: struct.pack_into("<d", b, HEAD, math.nan)), "out of range")
restart_case("time inf", craft("time_inf", lambda b: struct.pack_into("<d", b, HEAD, math.inf)), "out of range")
restart_case("negative steps", craft("steps", lambda b: struct.pack_into("<q", b, HEAD + 16, -5)), "out of range")
restart_case("state nan", craft("state_nan", lambda b: struct.pack_into("<d", b, state_at, math.nan)), "finite")
restart_case("state inf", craft("state_inf", lambda b: struct.pack_into("<d", b, state_at + 8, math.inf)), "finite")
restart_case("2^60 cells", craft("cells", lambda b: struct.pack_into("<Q", b, 16, 1 << 60)), "out of range")
restart_case("2^62 peaks per cell", craft("peaks", lambda b: struct.pack_into("<Q", b, HEAD - 8, 1 << 62)),
             "out of range")
restart_case("one peak fewer per cell", craft("fewer", lambda b: struct.pack_into("<Q", b, HEAD - 8, 5)), "corrupt checkpoint")
restart_case("another scene's hash", craft("hash", lambda b: struct.pack_into("<Q", b, 8, 12345)), "another scene")


def rename_first_output(new):
    def change(b):
        old = b"base_0000.vtu"
        i = bytes(b).rfind(old)
        assert i > 0
        struct.pack_into("<Q", b, i - 8, len(new))
        b[i:i + len(old)] = new
    return change


restart_case("output name ../evil.vtu", craft("name_up", rename_first_output(b"../evil.vtu")), "plain file name")
restart_case("output name with a quote", craft("name_quote", rename_first_output(b'x"y.vtu')), "plain file name")
restart_case("output name of another scene", craft("name_other", rename_first_output(b"othe_0000.vtu")),
             "not one of scene base's")
restart_case("output list 2^61 long", craft("entries", lambda b: struct.pack_into(
    "<Q", b, bytes(b).rfind(b"base_0000.vtu") - 8 - 8 - 8, 1 << 61)), "longer than the file")
restart_case("at the scene's end", os.path.join(good_out, "base.ckpt"), "nothing to continue", scene=short)
past = write(os.path.join(d, "past.toml"), BASE.replace("end = 0.05", "end = 0.03"))
restart_case("past the scene's end", os.path.join(good_out, "base.ckpt"), "nothing to continue", scene=past)
other = os.path.join(d, "elsewhere")
case("restart into another --out", run(ok_scene, other, "--restart", os.path.join(good_out, "base.ckpt")), 2,
     "not in the output directory", out=other)

# ---- 6. output folders: files and directories in the way, locks, other scenes' temporaries ------
for i, target in enumerate(["base.pvd", "base.ckpt", "base_0000.vtu", "base_diagnostics.csv", "base_probes.csv",
                            "base_last_good.vtu"]):
    dd = new_dir(f"target{i}")
    out = os.path.join(dd, "out")
    os.makedirs(os.path.join(out, target))
    case(f"a directory named {target} in the output folder", run(write(os.path.join(dd, "s.toml"), BASE), out), 2,
         "is a directory", out=out)
dd = new_dir("out_is_file")
write(os.path.join(dd, "out"), "x")
case("--out names a file", run(write(os.path.join(dd, "s.toml"), BASE), os.path.join(dd, "out")), 2, "is a file",
     out=os.path.join(dd, "out"))
dd = new_dir("scene_dir")
os.makedirs(os.path.join(dd, "scene.toml"))
case("the scene is a directory", run(os.path.join(dd, "scene.toml"), os.path.join(dd, "out")), 2, "is a directory",
     out=os.path.join(dd, "out"))
dd = new_dir("locked")
locked_out = os.path.join(dd, "out")
os.makedirs(locked_out)
lock_file = open(os.path.join(locked_out, "base.lock"), "w")
lock_file.write("424242\n")
lock_file.flush()
fcntl.flock(lock_file, fcntl.LOCK_EX | fcntl.LOCK_NB)  # held by this script, as by a running granfv
write(os.path.join(locked_out, "base_0003.vtu.part"), "a running run's temporary")
case("a second run of the same scene into one folder", run(write(os.path.join(dd, "s.toml"), BASE), locked_out), 2,
     "another granfv run of scene base (process 424242)", out=locked_out)


def other_scenes_kept(out):
    left = sorted(os.listdir(out))
    want = ["ab_0000.vtu.part", "abc.pvd.part", "base_0000.vtu"]
    missing = [f for f in want if f not in left]
    if missing:
        return f"missing {missing} in {left}"
    if "base_0001.vtu.part" in left or "base.pvd.part" in left:
        return f"the scene's own stale temporaries stayed: {left}"
    return ""


dd = new_dir("parts")
parts_out = os.path.join(dd, "out")
os.makedirs(parts_out)
for f in ["ab_0000.vtu.part", "abc.pvd.part", "base_0001.vtu.part", "base.pvd.part"]:
    write(os.path.join(parts_out, f), "x")
case("another scene's temporaries (ab, abc) stay; its own stale ones go",
     run(write(os.path.join(dd, "s.toml"), BASE.replace('name = "base"', 'name = "base"')), parts_out), 0, "wrote",
     check=lambda: other_scenes_kept(parts_out))

# ---- 7. restart edges that must work -----------------------------------------------------------
dd = new_dir("extend")
noint = BASE.replace("output_interval = 0.05\n", "").replace("output_times = [0.02]", "output_times = []")
ext_out = os.path.join(dd, "out")
subprocess.run([GRANFV, *run(write(os.path.join(dd, "a.toml"), noint), ext_out)], check=True, capture_output=True)
longer = write(os.path.join(dd, "b.toml"), noint.replace("end = 0.05", "end = 0.08"))


def extended():
    pvd = open(os.path.join(ext_out, "base.pvd")).read()
    if pvd.count("<DataSet") != 3 or 'timestep="0.08"' not in pvd:
        return "the extended .pvd: " + pvd
    return ""


case("extend end when output_interval is absent", run(longer, ext_out, "--restart", os.path.join(ext_out, "base.ckpt")),
     0, "wrote 3 VTU files", check=extended)
dd = new_dir("rows")
rows_out = os.path.join(dd, "out")
interval = BASE.replace("output_interval = 0.05", "output_interval = 0.01").replace("end = 0.05", "end = 0.03")
subprocess.run([GRANFV, *run(write(os.path.join(dd, "a.toml"), interval), rows_out)], check=True, capture_output=True)
shutil.copy(os.path.join(rows_out, "base.ckpt"), os.path.join(dd, "at_end.ckpt"))
longer_rows = write(os.path.join(dd, "b.toml"), interval.replace("end = 0.03", "end = 0.05"))
with open(os.path.join(rows_out, "base_diagnostics.csv"), "a") as f:  # a killed run's rows after its checkpoint
    f.write("0.031,0.001,1,1,1,1,1,1,1\n0.032,0.001,1,1,1,1,1,1,1\n0.03")


def rows_once():
    for csv in ["base_diagnostics.csv", "base_probes.csv"]:
        lines = open(os.path.join(rows_out, csv)).read().splitlines()[1:]
        t = [float(x.split(",")[0]) for x in lines]
        if t != sorted(t) or len(set(t)) != len(t) or any(x in (0.031, 0.032) for x in t):
            return f"{csv}: rows not once each in time order: {t}"
    return ""


case("restart after a kill: each CSV row once", run(longer_rows, rows_out, "--restart", os.path.join(dd, "at_end.ckpt")),
     0, "wrote", check=rows_once)

# ---- 8. command lines that were silently accepted ----------------------------------------------
plain = f"{SRC}/geo/chute_plain.geo"
d = new_dir("cli")
case("mesh: an unknown -setnumber name", ["mesh", plain, "-o", os.path.join(d, "o", "m.msh"), "-setnumber", "size_fra",
                                          "0.1"], 2, "declares no DefineConstant", out=os.path.join(d, "o"))
s = write(os.path.join(d, "geo.toml"), BASE.replace(MESH, plain))
case("run: an unknown -setnumber name", run(s, os.path.join(d, "o"), "-setnumber", "nosuch", "1"), 2,
     "parameter nosuch", out=os.path.join(d, "o"))
s2 = write(os.path.join(d, "geo_param.toml"), BASE.replace(MESH, plain).replace("[chute]", "[mesh.parameters]\nnosuch = 1.0\n[chute]"))
case("run: an unknown [mesh.parameters] name", run(s2, os.path.join(d, "o")), 2, "parameter nosuch", out=os.path.join(d, "o"))
case("run: -setnumber on a .msh scene", run(write(os.path.join(d, "msh.toml"), BASE), os.path.join(d, "o"), "-setnumber",
                                            "size_far", "1"), 2, "not a .geo file", out=os.path.join(d, "o"))
case("mesh: a dangling -setnumber", ["mesh", plain, "-o", os.path.join(d, "o", "m.msh"), "-setnumber", "size_far"], 2,
     "-setnumber", out=os.path.join(d, "o"))
case("run: a dangling -setnumber", run(s, os.path.join(d, "o"), "-setnumber"), 2, "setnumber", out=os.path.join(d, "o"))
case("mesh: -setnumber with a word", ["mesh", plain, "-o", os.path.join(d, "o", "m.msh"), "-setnumber", "size_far",
                                      "big"], 2, "expected a number", out=os.path.join(d, "o"))
case("mesh: a .msh given to mesh", ["mesh", MESH, "-o", os.path.join(d, "o", "m.msh")], 2, "expected a .geo file",
     out=os.path.join(d, "o"))
case("run: --threads -1", run(s, os.path.join(d, "o"), "--threads", "-1"), 2, "--threads", out=os.path.join(d, "o"))
case("run: --threads x", run(s, os.path.join(d, "o"), "--threads", "x"), 2, "--threads", out=os.path.join(d, "o"))
case("run: --threads 1000 (OpenMP would end the process under a memory limit)", run(s, os.path.join(d, "o"), "--threads", "1000"),
     2, "--threads 1000: expected at most", out=os.path.join(d, "o"))
case("run: --mesh-time-limit 0", run(s, os.path.join(d, "o"), "--mesh-time-limit", "0"), 2, "--mesh-time-limit",
     out=os.path.join(d, "o"))
case("run: --max-triangles 0", run(s, os.path.join(d, "o"), "--max-triangles", "0"), 2, "--max-triangles",
     out=os.path.join(d, "o"))
case("bench --cells 0", ["bench", "--cells", "0"], 2, "--cells")
case("bench --cells 1e12", ["bench", "--cells", "1e12"], 2, "--cells")
case("bench --order 7", ["bench", "--order", "7"], 2, "--order")
case("bench --steps 0", ["bench", "--steps", "0"], 2, "--steps")
case("bench --threads -3", ["bench", "--threads", "-3"], 2, "--threads")
case("verify --size -1", ["verify", "thacker", "--size", "-1"], 2, "--size")
case("verify --size 0", ["verify", "thacker", "--size", "0"], 2, "--size")
case("verify an unknown case", ["verify", "nosuch"], 2, "nosuch")
case("verify consistency with an unknown model", ["verify", "consistency", "--model", "fluid"], 2, "--model")
case("verify with an unknown limiter", ["verify", "thacker", "--limiter", "vanleer"], 2, "--limiter")
case("stability of a dry scene", ["stability", f"{SRC}/scenes/chute_dam_dry.toml", "--depth", "0.01", "--slope", "31"], 2, "mixture")
case("stability with a zero depth", ["stability", f"{SRC}/scenes/usgs_flume.toml", "--depth", "0", "--slope", "31"], 2, "--depth")
case("stability without a slope", ["stability", f"{SRC}/scenes/usgs_flume.toml", "--depth", "0.01"], 2, "--slope")
case("an unknown command", ["frobnicate"], 2, "subcommand")


# ---- 8b. inputs that ran to the end, or wrote what they should not (issue 37's escapes) ------
s, o = scene_with("[time]", '[boundaries]\noutflw = "wall"\n[time]', "boundary_typo")
case("a boundary the mesh does not have (a typo)", run(s, o), 2, "[boundaries] outflw: the mesh", out=o)
s, o = scene_with("end = 0.05", "end = 0", "end_zero")
case("[time] end = 0", run(s, o), 2, "[time] end: expected a number >= 1e-09", out=o)
s, o = scene_with("velocity = [0.0, 0.0]", "velocity = [1e308, 0.0]", "velocity_huge")
case("an initial speed of 1e308 m/s", run(s, o), 2, "above [numerics] max_speed", out=o)
dd = new_dir("part_dir")
part_out = os.path.join(dd, "out")
os.makedirs(os.path.join(part_out, "base_0000.vtu.part"))
case("a stale temporary that is a directory", run(write(os.path.join(dd, "s.toml"), BASE), part_out), 2,
     "is a directory where the run writes a temporary file", out=part_out)
dd = new_dir("stale_lock")
stale_out = os.path.join(dd, "out")
os.makedirs(stale_out)
gone = subprocess.Popen(["true"])
gone.wait()  # a process id that has ended
write(os.path.join(stale_out, "base.lock"), f"{gone.pid}\n")
case("a killed run's lock is taken over, and removed at the end",
     run(write(os.path.join(dd, "s.toml"), BASE), stale_out), 0, f"left by process {gone.pid}, which has ended",
     check=lambda: "the lock stayed" if os.path.exists(os.path.join(stale_out, "base.lock")) else "")
dead_folder = os.path.join(tempfile.gettempdir(), f"granfv-mesh-hostile-{os.getpid()}")
os.makedirs(dead_folder, exist_ok=True)
write(os.path.join(dead_folder, "owner"), f"{gone.pid}\n")
case("a killed process's mesh folder is cleared at the next meshing",
     ["mesh", plain, "-o", os.path.join(d, "cleared", "m.msh"), "-setnumber", "size_far", "0.1"], 0, "triangles",
     check=lambda: f"{dead_folder} stayed" if os.path.exists(dead_folder) else "")

# ---- 9. signals before the run's loop ----------------------------------------------------------
def run_signalled(args, delay, sig):
    p = subprocess.Popen([GRANFV, *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    time.sleep(delay)
    p.send_signal(sig)
    out, _ = p.communicate(timeout=60)
    return p.returncode, out


d = new_dir("signal")
loop_geo = write(os.path.join(d, "loop.geo"), "For i In {1:1e15}\nEndFor\n" + GEO_BASE)
signal_cases = [("SIGTERM while meshing (mesh)", ["mesh", loop_geo, "-o", os.path.join(d, "o1", "m.msh")],
                 os.path.join(d, "o1"), signal.SIGTERM),
                ("SIGINT while meshing (run)", run(write(os.path.join(d, "s.toml"), BASE.replace(MESH, loop_geo)),
                                                   os.path.join(d, "o2")), os.path.join(d, "o2"), signal.SIGINT),
                ("SIGTERM while meshing (info)", ["info", loop_geo], None, signal.SIGTERM)]

# ---- running ---------------------------------------------------------------------------------


def snapshot(path):
    if path is None or not os.path.exists(path):
        return None
    if os.path.isfile(path):
        return ("file", os.path.getsize(path))
    return sorted((f, os.path.getsize(os.path.join(path, f)), os.path.getmtime(os.path.join(path, f)))
                  for f in os.listdir(path))


passed = failed = 0


def report(ok, name, why, log=""):
    global passed, failed
    if ok:
        passed += 1
        if VERBOSE:
            print(f"ok   {name}")
    else:
        failed += 1
        print(f"FAIL {name}: {why}")
        for line in log.splitlines()[-6:]:
            print(f"  | {line}")


def workers_left():  # this corpus's own workers (other tests may be meshing at the same time)
    return subprocess.run(["pgrep", "-f", f"mesh-worker {loop_geo}"], capture_output=True).returncode == 0


for c in cases:
    if ONLY and ONLY not in c["name"]:
        continue
    before = snapshot(c["out"])
    try:
        p = subprocess.run([GRANFV, *c["args"]], capture_output=True, text=True, timeout=c["timeout"])
        code, log = p.returncode, p.stdout + p.stderr
    except subprocess.TimeoutExpired:
        report(False, c["name"], f"no answer within {c['timeout']} s")
        continue
    why = []
    if code != c["code"]:
        why.append(f"exit {code}, expected {c['code']}")
    if c["message"] not in log:
        why.append(f"the message lacks {c['message']!r}")
    if c["code"] != 0 and c["out"] is not None and snapshot(c["out"]) != before:
        why.append(f"{c['out']} changed: {before} -> {snapshot(c['out'])}")
    if os.path.exists(MARK) or os.path.exists(MARK + "_dir") or os.path.exists("/tmp/abs_escape_0000.vtu"):
        why.append("a file outside the output folder was created")
        for f in [MARK, MARK + "_dir"]:
            shutil.rmtree(f, ignore_errors=True) if os.path.isdir(f) else (os.path.exists(f) and os.remove(f))
    if c["check"] and not why:
        problem = c["check"]()
        if problem:
            why.append(problem)
    report(not why, c["name"], "; ".join(why), log)

for name, args, out, sig in signal_cases:
    if ONLY and ONLY not in name:
        continue
    code, log = run_signalled(args, 1.0, sig)
    why = []
    if code != 130:
        why.append(f"exit {code}, expected 130")
    if "interrupted while meshing" not in log:
        why.append("no message")
    if out and os.path.exists(out):
        why.append(f"{out} was created")
    if workers_left():
        why.append("a mesh worker is still running")
    report(not why, name, "; ".join(why), log)

if not ONLY or ONLY in "SIGKILL while meshing":  # the worker dies with its parent
    code, log = run_signalled(["mesh", loop_geo, "-o", os.path.join(d, "o3", "m.msh")], 1.0, signal.SIGKILL)
    time.sleep(0.5)
    report(code == -signal.SIGKILL and not workers_left(), "SIGKILL while meshing: no worker left",
           f"exit {code}, worker left: {workers_left()}", log)

lock_file.close()
shutil.rmtree(WORK, ignore_errors=True)
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
