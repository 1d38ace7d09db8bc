"""Pairs manifests of pipelines/Snakefile: read, check, refuse.

A manifest is a TSV (a tab in the header) or CSV file with a header row naming
its columns: `a`, `b` (required), `truth`, `sym`, `name` (optional), in any
order. One row is one pair; blank lines and lines starting with `#` are
skipped. Paths are relative to the data root (or absolute). Every problem is
reported as one line naming the file and its line number, before anything runs.
Standard library only."""
import csv
import os
import re

COLUMNS = ("name", "a", "b", "truth", "sym")
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+-]*$")


class ManifestError(Exception):
    pass


def stem(path):
    return os.path.splitext(os.path.basename(path))[0]


def read(path, data_root):
    """The pairs of manifest `path` as a list of dicts (name, a, b, truth, sym;
    a, b, truth, sym absolute paths or ''), each with its `line` number.
    Raises ManifestError with a one-line message on the first problem."""
    def fail(line, msg):
        raise ManifestError("manifest '%s' line %d: %s" % (path, line, msg))

    try:
        with open(path, newline="") as f:
            text = f.read()
    except OSError as e:
        raise ManifestError("cannot read manifest '%s': %s" % (path, e.strerror))
    lines = [(i + 1, l) for i, l in enumerate(text.splitlines())
             if l.strip() and not l.lstrip().startswith("#")]
    if not lines:
        raise ManifestError("manifest '%s' is empty" % path)
    head_no, head = lines[0]
    delim = "\t" if "\t" in head else ","
    header = [h.strip() for h in next(csv.reader([head], delimiter=delim))]
    for h in header:
        if h not in COLUMNS:
            fail(head_no, "unknown column '%s' (known: %s)" % (h, ", ".join(COLUMNS)))
    if len(set(header)) != len(header):
        fail(head_no, "a column is named twice")
    for h in ("a", "b"):
        if h not in header:
            fail(head_no, "no column '%s' in the header" % h)

    pairs, names, meshes = [], {}, {}
    for no, line in lines[1:]:
        fields = next(csv.reader([line], delimiter=delim))
        if len(fields) != len(header):
            fail(no, "%d fields, the header has %d" % (len(fields), len(header)))
        row = {h: v.strip() for h, v in zip(header, fields)}
        pair = {"line": no}
        for h in ("a", "b", "truth", "sym"):
            v = row.get(h, "")
            if not v:
                if h in ("a", "b"):
                    fail(no, "column '%s' is empty" % h)
                pair[h] = ""
                continue
            p = v if os.path.isabs(v) else os.path.join(data_root, v)
            p = os.path.abspath(p)
            if not os.path.isfile(p):
                fail(no, "%s file '%s' not found (as %s)" % (h, v, p))
            pair[h] = p
        for h in ("a", "b"):
            s = stem(pair[h])
            if not NAME_RE.match(s):
                fail(no, "mesh file name '%s' has characters other than A-Za-z0-9._+-" % s)
            if meshes.setdefault(s, pair[h]) != pair[h]:
                fail(no, "mesh '%s' is not %s, which has the same name (per-mesh files are named by it)"
                     % (pair[h], meshes[s]))
        if stem(pair["a"]) == stem(pair["b"]):
            fail(no, "a and b are the same mesh '%s'" % stem(pair["a"]))
        name = row.get("name") or "%s--%s" % (stem(pair["a"]), stem(pair["b"]))
        if not NAME_RE.match(name):
            fail(no, "pair name '%s' has characters other than A-Za-z0-9._+-" % name)
        if name in names:
            fail(no, "pair name '%s' is already on line %d" % (name, names[name]))
        names[name] = no
        pair["name"] = name
        pairs.append(pair)
    if not pairs:
        raise ManifestError("manifest '%s' has no pairs" % path)
    return pairs


def off_vertices(path):
    """The vertex count in an OFF file's header (0 when it cannot tell)."""
    try:
        with open(path, "rb") as f:
            toks = []
            for raw in f:
                line = raw.split(b"#", 1)[0].strip()
                if not line:
                    continue
                toks += line.split()
                if toks and toks[0].upper().endswith(b"OFF"):
                    toks = toks[1:]
                if toks:
                    return int(toks[0])
                if f.tell() > 4096:
                    break
    except (OSError, ValueError):
        pass
    return 0
