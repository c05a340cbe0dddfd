#!/usr/bin/env python3
"""The table of the paper's claims (SPEC section 7) under the spec's defaults, from ftc's output.

    ftc paper --out P --no-figures
    ftc observer-study --out O
    ftc run --scenario paper-fault-literal --controller ctc --out LC --no-figures
    ftc run --scenario paper-fault-literal --controller nftsmc --out LN --no-figures
    python3 scripts/book/claims.py P O LC LN [--book docs/src]

Rewrites block `paper-claims` of results/paper.md and `observer-study` of
results/observer-study.md.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from _common import book_dir, csv_columns, f, g, load_json, table, write


def by_id(runs: list[dict]) -> dict:
    return {r["id"]: r for r in runs}


def lower_count(m: dict) -> tuple[int, int]:
    """Joint-windows after the first fault (all but the first window) where FxTSMO + LPF has the
    lower estimation RMS than the FxTSOSMO, and how many there are."""
    a, b = m["estimation_rms"]["fxtsosmo"], m["estimation_rms"]["fxtsmo"]
    cells = [(a[j][w], b[j][w]) for j in range(len(a)) for w in range(1, len(a[j]))]
    return sum(1 for x, y in cells if y < x), len(cells)


def means(e: list[list[float]], w: int) -> float:
    return sum(j[w] for j in e) / len(e)


def study_rows(study: dict) -> list[tuple[dict, float, float, float, float]]:
    out = []
    for c in study["cases"]:
        a, b = c["estimation_rms"]["fxtsosmo"], c["estimation_rms"]["fxtsmo"]
        out.append((c, means(a, 1), means(a, 2), means(b, 1), means(b, 2)))
    return out


def observer_study_table(study: dict) -> str:
    rows = []
    for c, a1, a2, b1, b2 in study_rows(study):
        rows.append([f"`{c['id']}`", g(c["phi_f"]), c["substeps"], f(a1), f(a2), f(b1), f(b2), "FxTSMO + LPF" if b2 < a2 else "FxTSOSMO", "yes" if c["completed"] else "no"])
    head = ["case", "phi_f (s)", "Euler sub-steps", "FxTSOSMO 10-20 s", "FxTSOSMO 20-40 s", "FxTSMO + LPF 10-20 s", "FxTSMO + LPF 20-40 s", "lower in 20-40 s", "completed"]
    return table(head, rows)


def ranges(study: dict) -> dict:
    rows = study_rows(study)
    phi = [(c["phi_f"], b2 < a2) for c, a1, a2, b1, b2 in rows if c["id"].startswith("phi_f")]
    sub = [(c["substeps"], b2 < a2) for c, a1, a2, b1, b2 in rows if c["id"].startswith("substeps")]
    win_phi = [p for p, w in phi if w]
    lose_phi = [p for p, w in phi if not w]
    win_sub = [s for s, w in sub if w]
    lose_sub = [s for s, w in sub if not w]
    own = [(a1, a2) for c, a1, a2, b1, b2 in rows if c["id"].startswith("substeps")]
    return {
        "win_phi": (min(win_phi), max(win_phi)) if win_phi else None,
        "lose_phi_low": max([p for p in lose_phi if not win_phi or p < min(win_phi)], default=None),
        "lose_phi_high": min([p for p in lose_phi if win_phi and p > max(win_phi)], default=None),
        "win_sub": min(win_sub) if win_sub else None,
        "lose_sub": sorted(lose_sub),
        "own": (min(x for x, _ in own), max(x for x, _ in own), min(y for _, y in own), max(y for _, y in own)),
    }


def reaching_chatter_end(csv: Path, before: float = 10.0, jump: float = 1.0) -> float:
    """Last sample before `before` s at which some joint's torque increment changes sign with a
    size above `jump` N m: the end of the period-2 chatter."""
    col = csv_columns(csv)
    t = col("t")
    last = 0.0
    for j in (1, 2, 3):
        tau = col(f"tau{j}")
        for k in range(2, len(tau)):
            if t[k] >= before:
                break
            d0, d1 = tau[k - 1] - tau[k - 2], tau[k] - tau[k - 1]
            if d0 * d1 < 0 and abs(d1) > jump:
                last = max(last, t[k])
    return last


def claims_table(paper: Path, study: dict, lit_ctc: dict, lit_nftsmc: dict) -> str:
    m = by_id(load_json(paper / "metrics.json")["runs"])
    fg, fc, fn = m["fault-gfxtsmc"], m["fault-ctc"], m["fault-nftsmc"]
    low, cells = lower_count(fg)
    r = ranges(study)
    est = "FxTSMO + LPF has the lower estimation RMS in {} of {} joint-windows after the faults (estimation table above).".format(low, cells)
    obs = (
        f" `ftc observer-study` (table in the observer study): by the mean over joints in 20-40 s, FxTSMO + LPF wins for phi_f from {g(r['win_phi'][0])} to {g(r['win_phi'][1])} s "
        f"and for {r['win_sub']} or more sub-steps, and loses with phi_f <= {g(r['lose_phi_low'])} s, phi_f >= {g(r['lose_phi_high'])} s or {'-'.join(str(s) for s in r['lose_sub'])} sub-steps. "
        f"The FxTSOSMO's own error hardly moves with the sub-steps (mean over joints {r['own'][0]:.3f}-{r['own'][1]:.3f} rad/s² in 10-20 s, {r['own'][2]:.3f}-{r['own'][3]:.3f} in 20-40 s). "
        "Its xi is rate-limited by its adaptive gain at the abrupt onsets (xi' = k sign(e_o), k starting at 3) and settles into a sampled limit cycle of about 0.2 rad/s². k(t) does follow the faults (fig03)."
    )
    holds1 = "**no**" if low > cells / 2 else "yes"
    j1 = [x["tracking_rms"][0][1] for x in (fc, fn, fg)]
    cart = [x["cartesian_rms"][2] for x in (fc, fn, fg)]
    holds2 = "**yes**" if j1[0] > j1[1] > j1[2] and cart[0] > cart[1] > cart[2] else "**no**"
    chat = [v for v in fn["torque_chatter"]]
    late = [w[-1] for x in (fc, fn, fg) for w in x["torque_chatter_windows"]]
    end = reaching_chatter_end(paper / "runs" / "fault-nftsmc.csv")
    smooth = (
        f"NFTSMC chatters with period 2 samples during its reaching phase (until {end:.2f} s, fig07; chatter {chat[0]:.0f}-{chat[1]:.0f} N m on joints 1-2): "
        "its effective loop gain `K/c_s * k2 (p/q) |e'|^(p/q-1)` exceeds 2/h while |e'| is large. "
        f"After the transient all three are equally smooth ({min(late):.3f}-{max(late):.3f} N m, 20-40 s)."
    )
    lit = m["fault-literal-gfxtsmc"]
    e2 = max(abs(x) for x in csv_columns(paper / "runs" / "fault-literal-gfxtsmc.csv")("e2"))
    diverge = all(not x["completed"] for x in (lit, lit_ctc, lit_nftsmc))
    literal = (
        f"GFxTSMC: stopped at {lit['stop']['time']:.3f} s ({lit['stop']['message']}; |e2| had reached {e2:.2f} rad); "
        f"CTC stops at {lit_ctc['stop']['time']:.3f} s ({lit_ctc['stop']['signal']} = {lit_ctc['stop']['value']:.4g}), "
        f"NFTSMC at {lit_nftsmc['stop']['time']:.3f} s ({lit_nftsmc['stop']['signal']} = {lit_nftsmc['stop']['value']:.4g}), "
        "with `ftc run --scenario paper-fault-literal --controller ctc` (or `nftsmc`)"
    )
    ln, lg = m["lumped-nftsmc"], m["lumped-gfxtsmc"]
    rn = [j[2] for j in ln["tracking_rms"]]
    rg = [j[2] for j in lg["tracking_rms"]]
    pk = (lg["tracking_max"][1][2], ln["tracking_max"][1][2])
    lumped = (
        f"20-40 s RMS joints 1-3: NFTSMC {', '.join(g(v, 1e3) for v in rn)} mrad, GFxTSMC {', '.join(g(v, 1e3) for v in rg)} mrad"
        + (f"; but joint 2's peak at the fault onset is larger under GFxTSMC ({g(pk[0], 1e3)} vs {g(pk[1], 1e3, 2)} mrad)" if pk[0] > pk[1] else "")
    )
    holds5 = "**yes, by RMS**" if all(a < b for a, b in zip(rg, rn)) else "**no**"
    rows = [
        ["Fig. 2-3: FxTSOSMO estimates Omega better than FxTSMO + LPF", holds1, est + obs],
        ["Fig. 4-8: CTC degrades after the faults, NFTSMC is better, GFxTSMC best, in joint and Cartesian space", holds2,
         f"joint 1 RMS 10-20 s: {' / '.join(g(v, 1e3, 2) for v in j1)} mrad (CTC / NFTSMC / GFxTSMC); wrist centre 20-40 s: {' / '.join(g(v, 1e3) for v in cart)} mm"],
        ["control inputs stay smooth", "**CTC, GFxTSMC yes; NFTSMC no**", smooth],
        ["`paper-fault-literal` diverges for every controller", "**yes**" if diverge else "**no**", literal],
        ["Fig. 9-10: under `paper-lumped`, GFxTSMC tracks well where NFTSMC does not", holds5, lumped],
    ]
    return table(["claim", "holds?", "numbers"], rows)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("paper", type=Path, help="output of `ftc paper --out P`")
    p.add_argument("observer_study", type=Path, help="output of `ftc observer-study --out O`")
    p.add_argument("literal_ctc", type=Path, help="output of `ftc run --scenario paper-fault-literal --controller ctc --out LC`")
    p.add_argument("literal_nftsmc", type=Path, help="the same with --controller nftsmc")
    p.add_argument("--book")
    a = p.parse_args(argv)
    book = book_dir(a.book)
    study = load_json(a.observer_study / "observer_study.json")
    lc = load_json(a.literal_ctc / "metrics.json")["runs"][0]
    ln = load_json(a.literal_nftsmc / "metrics.json")["runs"][0]
    write(book, "results/paper.md", "paper-claims", claims_table(a.paper, study, lc, ln))
    write(book, "results/observer-study.md", "observer-study", observer_study_table(study))


if __name__ == "__main__":
    main()
