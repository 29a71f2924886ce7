"""What the bench scripts share: the rotated order of alternating runs and the table's output."""


def rotated(variants, r):
    """The variants in the order of run r: each starts one place later than in the run before, so
    that the machine's drift falls on all of them alike."""
    k = r % len(variants)
    return variants[k:] + variants[:k]


def emit(lines, out=None):
    """Prints the table's lines and, with `out`, writes them there as Markdown."""
    text = "\n".join(lines) + "\n"
    print(text)
    if out:
        with open(out, "w") as f:
            f.write(text)


def arguments(doc):
    """The options every bench script takes (--lobatto, --repeat, --out); a script adds its own."""
    import argparse
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lobatto", default="build/lobatto")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", help="also write the tables as Markdown to this file")
    return ap
