#!/usr/bin/env python3
"""Writes the (2, 4) and (4, 8) configurations of layouts A, B and C from their
(3, 6) files, which are the hand-written originals: only the name, the
description, the responder count and the incident count change.

Run from anywhere: python3 tools/make_scenarios.py
"""
import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIOS = os.path.join(HERE, "..", "scenarios")

for layout in "abc":
    src = open(os.path.join(SCENARIOS, f"layout-{layout}-3x6.yaml")).read()
    for agents, incidents in ((2, 4), (4, 8)):
        out = src
        out = out.replace(f"layout-{layout}-3x6", f"layout-{layout}-{agents}x{incidents}")
        out = out.replace("3 responders, 6 incidents", f"{agents} responders, {incidents} incidents")
        out = out.replace("Configuration (3, 6)", f"Configuration ({agents}, {incidents})")
        out = out.replace(" (the paper's headline setting)", "")
        out = re.sub(r"(responders:\n  count: )3", rf"\g<1>{agents}", out)
        out = re.sub(r"(incidents:\n  count: )6", rf"\g<1>{incidents}", out)
        header = f"# Generated from layout-{layout}-3x6.yaml by tools/make_scenarios.py; edit that file.\n"
        with open(os.path.join(SCENARIOS, f"layout-{layout}-{agents}x{incidents}.yaml"), "w") as f:
            f.write(header + out)
print("wrote the (2, 4) and (4, 8) scenarios")
