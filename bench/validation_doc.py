#!/usr/bin/env python3
"""Write the case tables of docs/VALIDATION.md from the suite itself.

    tribodem validate --json val.json && python3 bench/validation_doc.py val.json > docs/VALIDATION-cases.md

Reads the case names from crates/validation/src/cases.rs and every check (quantity, expected
value, tolerance, source) from the JSON of `tribodem validate`.
"""
import json, re, sys

GROUPS = [
    ("CO", "1.1 Chung & Ooi (2011) particle-impact benchmarks (soft-sphere DEM, Hertz–Mindlin)"),
    ("HZ", "1.2 Hertz contact (ball on coating): point contact and the 2D line contact"),
    ("BPM", "1.3 Bonded-particle model"),
    ("CB", "1.3b Contact bonds (this project's cases)"),
    ("NS", "1.4 Non-smooth contact dynamics (Moreau–Jean + NLGS), 2D discs, LMGC90 laws"),
    ("EX", "1.5 Explicit integrator checks"),
    ("AD", "1.6 Adhesion (DMT, JKR, AFM inversion)"),
]

def tolerance(t):
    if "relative" in t:
        return f"rel {t['relative']:g}"
    if "absolute" in t:
        return f"abs {t['absolute']:g}"
    return json.dumps(t)

def main():
    checks = json.load(open(sys.argv[1]))["cases"]
    text = open("crates/validation/src/cases.rs").read()
    names = dict(re.findall(r'id: "([^"]+)",\s*name: "([^"]+)"', text))
    by_case = {}
    for c in checks:
        by_case.setdefault(c["id"], []).append(c)
    for prefix, title in GROUPS:
        ids = [i for i in by_case if i.split("-")[0] == prefix]
        if not ids:
            continue
        print(f"### {title}\n")
        for i in ids:
            rows = by_case[i]
            print(f"**{i}** — {names.get(i, '')}. Source: {rows[0]['source'].replace('SPEC.md ', '')}.\n")
            print("| quantity | expected | tolerance |")
            print("|---|---|---|")
            for r in rows:
                print(f"| {r['quantity']} | {r['expected']:.6g} | {tolerance(r['tolerance'])} |")
            print()

main()
