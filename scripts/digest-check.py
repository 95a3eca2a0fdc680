#!/usr/bin/env python3
"""Recompute the digest of design documents, independently of the Rust code.

A second implementation of docs/DESIGN-JSON.md, "digest: the content digest" (Python 3
standard library only, exact rational arithmetic for the numbers, no float formatting of
Python's): for every document given (a directory: every *.json under it) it prints

    ok       FILE sha256:...                                (stored digest recomputed)
    MISMATCH FILE: stored sha256:..., recomputed sha256:...

and exits 0 when every document agrees, except those named with --mismatch, which must
disagree (a deliberately wrong fixture: this shows that the check can fail); 1 when one does
not; 2 for a file that is not a JSON document with a top-level "digest" string.

    python3 scripts/digest-check.py specs/ --mismatch specs/invalid/documents/wrong-digest.json
"""

import argparse
import hashlib
import json
import sys
from fractions import Fraction
from pathlib import Path

DIGEST_KEY = "digest"
PREFIX = "sha256:"
# Integral values of magnitude below 2^53 are written as integers (step 3).
EXACT_INT = 2**53


def floor_log10(f):
    """The integer e with 10^e <= f < 10^(e+1), for a positive Fraction f (exact)."""
    e = len(str(f.numerator)) - len(str(f.denominator))
    while Fraction(10) ** e > f:
        e -= 1
    while Fraction(10) ** (e + 1) <= f:
        e += 1
    return e


def shortest_digits(x):
    """(s, n): the digits s (an int) and exponent n with s * 10^n == the decimal that
    ECMAScript's Number::toString chooses for the positive finite x: the fewest digits k
    whose decimal reads back as x; among those, the one closest to x; of two equally close,
    the one with s even (ECMA-262 Number::toString step 5, RFC 8785 section 3.2.2.3)."""
    f = Fraction(x)
    e10 = floor_log10(f)
    for k in range(1, 18):
        n = e10 - k + 1
        q = f / Fraction(10) ** n  # in [10^(k-1), 10^k)
        lo = q.numerator // q.denominator
        fits = [s for s in (lo, lo + 1) if float(f"{s}e{n}") == x]
        if fits:
            # Closest to x; on a tie, the even s.
            return min(fits, key=lambda s: (abs(Fraction(s) - q), s % 2)), n
    raise ValueError(f"no decimal of at most 17 digits reads back as {x!r}")


def canonical_number(x):
    """Step 3: the f64's integer form below 2^53, else <d>[.<ddd>]e<exp>."""
    x = float(x)
    if x != x or x in (float("inf"), float("-inf")):
        raise ValueError("a non-finite number")
    if x.is_integer() and abs(x) < EXACT_INT:
        return str(int(x))
    s, n = shortest_digits(abs(x))
    digits = str(s).rstrip("0")
    exp = n + len(str(s)) - 1
    mantissa = digits[0] + ("." + digits[1:] if len(digits) > 1 else "")
    return ("-" if x < 0 else "") + f"{mantissa}e{exp}"


SHORT_ESCAPES = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\f": "\\f", "\n": "\\n",
                 "\r": "\\r", "\t": "\\t"}


def canonical_string(s):
    """Step 4."""
    out = ['"']
    for c in s:
        if c in SHORT_ESCAPES:
            out.append(SHORT_ESCAPES[c])
        elif ord(c) < 0x20:
            out.append(f"\\u{ord(c):04x}")
        else:
            out.append(c)
    out.append('"')
    return "".join(out)


def canonical(v, top=False):
    """Steps 1 to 4: the canonical text of the JSON value v."""
    if v is None:
        return "null"
    if v is True:
        return "true"
    if v is False:
        return "false"
    if isinstance(v, (int, float)):
        return canonical_number(v)
    if isinstance(v, str):
        return canonical_string(v)
    if isinstance(v, list):
        return "[" + ",".join(canonical(item) for item in v) + "]"
    keys = sorted((k for k in v if not (top and k == DIGEST_KEY)),
                  key=lambda k: k.encode("utf-8"))
    return "{" + ",".join(canonical_string(k) + ":" + canonical(v[k]) for k in keys) + "}"


def digest(doc):
    """Step 5: "sha256:" and the hex SHA-256 of the canonical UTF-8 bytes."""
    return PREFIX + hashlib.sha256(canonical(doc, top=True).encode("utf-8")).hexdigest()


def no_duplicates(pairs):
    seen = {}
    for k, v in pairs:
        if k in seen:
            raise ValueError(f"duplicate key {k!r}")
        seen[k] = v
    return seen


def refuse_constant(name):
    raise ValueError(f"{name} is not JSON")


def load(path):
    """The document at path, or a ValueError / OSError saying why not."""
    text = path.read_text(encoding="utf-8")
    doc = json.loads(text, object_pairs_hook=no_duplicates, parse_constant=refuse_constant)
    if not isinstance(doc, dict) or not isinstance(doc.get(DIGEST_KEY), str):
        raise ValueError('not a design document: no top-level "digest" string')
    return doc


def documents(paths):
    """Every document named or under a named directory, each once, in order."""
    seen = set()
    for p in paths:
        for doc in sorted(p.rglob("*.json")) if p.is_dir() else [p]:
            if doc.resolve() not in seen:
                seen.add(doc.resolve())
                yield doc


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="+", type=Path, help="documents or directories")
    ap.add_argument("--mismatch", action="append", default=[], type=Path,
                    help="a document whose stored digest must disagree (repeatable)")
    ap.add_argument("--unreadable", action="append", default=[], type=Path,
                    help="a document that must be refused as JSON, e.g. for a duplicate key (repeatable)")
    args = ap.parse_args()
    expect = {p.resolve() for p in args.mismatch}
    refuse = {p.resolve() for p in args.unreadable}
    code, checked = 0, 0
    for path in documents(args.paths + args.mismatch):
        checked += 1
        try:
            doc = load(path)
        except (OSError, ValueError) as e:
            if path.resolve() in refuse:
                print(f"refused  {path}: {e}")
            else:
                print(f"ERROR    {path}: {e}")
                code = 2
            continue
        if path.resolve() in refuse:
            print(f"error: {path}: expected it to be refused")
            code = max(code, 1)
        stored, mine = doc[DIGEST_KEY], digest(doc)
        agrees = stored == mine
        if agrees:
            print(f"ok       {path} {mine}")
        else:
            print(f"MISMATCH {path}: stored {stored}, recomputed {mine}")
        if agrees == (path.resolve() in expect):
            print(f"error: {path}: expected {'a mismatch' if agrees else 'agreement'}")
            code = max(code, 1)
    print(f"{checked} documents checked")
    return code


if __name__ == "__main__":
    sys.exit(main())
