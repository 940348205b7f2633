#!/usr/bin/env python3
"""Parameter files of every generation's best and per-gene mean genome of a GA run.

Usage: generation_genomes.py GENERATIONS_CSV OUTDIR [--controller ID]

`formica evolve` writes best.yaml and mean.yaml for the last generation only; its
generations.csv holds both genomes of every generation (columns best.GENE and mean.GENE,
printed at full precision). This writes OUTDIR/gen-NNN-best.yaml and gen-NNN-mean.yaml
(parameter files `formica evaluate` takes, controller formica.cpfa unless --controller
says otherwise) and prints their paths in generation order. scripts/iant_swap.sh uses it
to add (d)'s genomes, which span a wide range of skill, to the rank test.
"""
import csv
import os
import sys


def main():
    args = sys.argv[1:]
    controller = "formica.cpfa"
    if "--controller" in args:
        k = args.index("--controller")
        if k + 1 >= len(args):
            sys.exit(__doc__)
        controller = args[k + 1]
        del args[k:k + 2]
    if len(args) != 2:
        sys.exit(__doc__)
    table, outdir = args
    with open(table) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{table}: no generations")
    genes = [c.split(".", 1)[1] for c in rows[0] if c.startswith("best.")]
    if not genes:
        sys.exit(f"{table}: no best.GENE columns (not a formica evolve generations.csv?)")
    os.makedirs(outdir, exist_ok=True)
    for row in rows:
        g = int(row["generation"])
        for kind in ("best", "mean"):
            path = os.path.join(outdir, f"gen-{g:03d}-{kind}.yaml")
            lines = [f"# The {kind} genome of generation {g} of {table}",
                     f"# (best fitness {row['best']}, mean {row['mean']}; scripts/generation_genomes.py).",
                     f"controller: {controller}"]
            # The CSV's numbers are written in full (round-trip) precision: copied as text.
            lines += [f"{gene}: {row[kind + '.' + gene]}" for gene in genes]
            tmp = path + ".tmp"
            with open(tmp, "w") as f:
                f.write("\n".join(lines) + "\n")
            os.replace(tmp, path)
            print(path)


if __name__ == "__main__":
    main()
