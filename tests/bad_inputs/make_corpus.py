#!/usr/bin/env python3
"""Regenerates the malformed-dataset corpus from the first rows of tests/fixtures/synthetic.csv.
Run from this folder: python3 make_corpus.py. Each bad file has one defect; cases.toml says what
the error must name. Files under good/ are well-formed variants that must load."""
import os
src = open("../fixtures/synthetic.csv").read().splitlines()
header, rows = src[0], src[1:61]
H = header.split(",")
def w(name, text, binary=False, folder="datasets"):
    p = os.path.join(folder, name)
    with open(p, "wb") as f:
        f.write(text if binary else text.encode())
def table(h, rs, sep=",", eol="\n"):
    return eol.join([sep.join(h)] + [sep.join(r) for r in rs]) + eol
R = [r.split(",") for r in rows]
def edit(row, col, val):
    rs = [list(r) for r in R]; rs[row][H.index(col)] = val; return rs
def drop(col):
    i = H.index(col); return [c for j, c in enumerate(H) if j != i], [[c for j, c in enumerate(r) if j != i] for r in R]
w("missing_column.csv", table(*drop("grf_HL")))
w("missing_time.csv", table(*drop("t_s")))
w("duplicated_column.csv", table(H + ["tau_FR_k"], [r + ["0.0"] for r in R]))
w("misspelt_column.csv", table([c if c != "tau_HR_h2" else "tau_HR_H2" for c in H], R))
w("misspelt_grf.csv", table([c if c != "grf_FL" else "grf_LF" for c in H], R))
w("text_cell.csv", table(H, edit(3, "tau_FL_h2", "abc")))
w("nan_cell.csv", table(H, edit(7, "grf_HR", "NaN")))
w("inf_cell.csv", table(H, edit(9, "tau_HL_k", "inf")))
w("neg_inf_cell.csv", table(H, edit(2, "tau_FR_h1", "-inf")))
w("empty_cell.csv", table(H, edit(5, "tau_HR_k", "")))
w("blank_time.csv", table(H, edit(0, "t_s", " ")))
rs = [list(r) for r in R]; rs[10][0], rs[11][0] = rs[11][0], rs[10][0]
w("unsorted_time.csv", table(H, rs))
w("duplicate_time.csv", table(H, edit(20, "t_s", R[19][0])))
w("negative_grf.csv", table(H, edit(12, "grf_FL", "-0.5")))
w("zero_rows.csv", header + "\n")
w("one_row.csv", table(H, R[:1]))
w("too_few_rows.csv", table(H, R[:15]))
w("huge_header.csv", ",".join(H + ["x%d" % i for i in range(150000)]) + "\n" + "\n".join(rows[:3]) + "\n")
w("semicolon_delimiter.csv", table(H, R, sep=";"))
w("tab_delimiter.csv", table(H, R, sep="\t"))
w("empty_file.csv", "")
w("only_newlines.csv", "\n\n\n")
rs = [list(r) for r in R]; rs[6] = rs[6][:10]
w("ragged_row.csv", table(H, rs))
rs = [list(r) for r in R]; rs[8] = rs[8] + ["1.0", "2.0"]
w("extra_field_row.csv", table(H, rs))
w("binary_garbage.csv", bytes(range(256)) * 8, binary=True)
w("latin1_header.csv", ("t_s,tau_FR_h1\xe9," + ",".join(H[2:]) + "\n").encode("latin-1") + "\n".join(rows).encode() + b"\n", binary=True)
w("number_with_comma_decimal.csv", table(H, edit(4, "tau_FR_h2", "0,5")))
w("hex_number.csv", table(H, edit(14, "grf_HL", "0x10")))
# a bad sidecar beside a good CSV
w("bad_sidecar.csv", table(H, R)); w("bad_sidecar.json", "{ not json")
# well-formed variants
w("crlf.csv", table(H, R, eol="\r\n"), folder="good")
w("bom.csv", "\ufeff" + table(H, R), folder="good")
w("extra_columns.csv", table(["note"] + H + ["pitch_deg"], [["x"] + r + ["0.1"] for r in R]), folder="good")
w("reordered_columns.csv", table(H[::-1], [r[::-1] for r in R]), folder="good")
w("spaces_after_commas.csv", table(H, R, sep=", "), folder="good")
