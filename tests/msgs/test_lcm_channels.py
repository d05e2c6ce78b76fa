#!/usr/bin/env python3
"""msgs/lcm_channels.h and its Python twin msgs/lcm_channels.py name the same
channels with the same strings, and msgs/LCM_CHANNELS.md's table lists exactly
those; no C/C++ source outside msgs/ spells a channel as a string literal."""
import os
import re
import sys

repo = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(repo, "msgs"))
import lcm_channels  # noqa: E402

fails = 0


def check(cond, name, why=""):
    global fails
    print(("ok - " if cond else "not ok - ") + name + ("" if cond else ": " + why))
    fails += 0 if cond else 1


hdr = open(os.path.join(repo, "msgs", "lcm_channels.h")).read()
c_names = dict(re.findall(r'^#define\s+LCM_CHANNEL_(\w+)\s+"([^"]*)"', hdr, re.M))
py_names = {k: v for k, v in vars(lcm_channels).items() if k.isupper() and isinstance(v, str)}
check(len(c_names) >= 6, "lcm_channels.h: %d channels parsed" % len(c_names), str(c_names))
check(c_names == py_names, "lcm_channels.h and lcm_channels.py agree (names and strings)",
      "only in C: %s; only in Python: %s" % (sorted(set(c_names.items()) - set(py_names.items())),
                                            sorted(set(py_names.items()) - set(c_names.items()))))
check(sorted(lcm_channels.ALL) == sorted(py_names.values()), "lcm_channels.ALL lists every channel",
      "%s vs %s" % (sorted(lcm_channels.ALL), sorted(py_names.values())))
check(all(k == v for k, v in c_names.items()), "every macro LCM_CHANNEL_X is the string \"X\"", str(c_names))

md = open(os.path.join(repo, "msgs", "LCM_CHANNELS.md")).read()
table = set(re.findall(r"^\| `([A-Z0-9_]+)` \|", md, re.M))
check(table == set(c_names.values()), "LCM_CHANNELS.md's table lists exactly these channels",
      "table %s, header %s" % (sorted(table), sorted(c_names.values())))

# The programs use the header: no "CHANNEL" literal in C/C++ sources outside msgs/.
lit = re.compile(r'"(%s)"' % "|".join(map(re.escape, c_names.values())))
found = []
for top in ("executive", "sim", "bench", "common", "planner", "tools"):
    for d, _, files in os.walk(os.path.join(repo, top)):
        for f in files:
            if f.endswith((".c", ".h", ".cpp", ".hpp")):
                p = os.path.join(d, f)
                for i, line in enumerate(open(p, errors="replace"), 1):
                    if lit.search(line):
                        found.append("%s:%d" % (os.path.relpath(p, repo), i))
check(not found, "no C/C++ program source spells a channel name as a literal", ", ".join(found[:10]))
sys.exit(1 if fails else 0)
