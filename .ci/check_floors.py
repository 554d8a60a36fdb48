"""CI: the minimum-versions environment really holds the floors of requirements-min.txt."""

import sys
from importlib.metadata import version

from packaging.version import Version

bad = []
for raw in open(sys.argv[1], encoding="utf-8"):
    line = raw.split("#", 1)[0].strip()
    if line:
        name, floor = line.split("==")
        got = version(name)
        print(f"  {name}=={got}")
        if Version(got) != Version(floor):
            bad.append(f"{name}: installed {got}, floor {floor}")
if bad:
    sys.exit("not the floors: " + "; ".join(bad))
