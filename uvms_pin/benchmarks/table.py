"""The suite's results as a table (:func:`format_table`): ratios, targets and verdicts."""

from __future__ import annotations

from typing import Any

__all__ = ["format_table"]


def verdict(row: dict[str, Any]) -> str:
    """`` (met)``, `` (not met)`` or nothing; and the moonshot's, where there is one."""
    met = row.get("met")
    if met is None:
        return ""
    text = " (met" if met else " (not met"
    if row.get("moonshot_met") is not None:
        text += f"; moonshot {row['moonshot']} " + ("met" if row["moonshot_met"] else "not met")
    return text + ")"


def table_line(r: dict[str, Any]) -> str:
    """One row of the table: times, rates (steps or states per second) or a ratio only."""
    target = r.get("target", "")
    ratio = f"{r['ratio']:>9.3f}" if "ratio" in r else f"{'':>9}"
    if "us" in r:
        base = r.get("baseline_us")
        return (f"{r['name']:<42}{r['us']:>10.2f}us"
                + (f"{base:>10.2f}us{ratio}  {r['baseline']} / {target}"
                   if base is not None else ""))
    for key, unit in (("steps_per_s", "/s"), ("states_per_s", "/s")):
        if key in r:
            base = r.get("baseline_steps_per_s")
            if key == "states_per_s":
                base = r["threads"] * r["single_thread_states_per_s"]
            return (f"{r['name']:<42}{r[key]:>10.0f}{unit}"
                    + (f"{base:>10.0f}{unit}{ratio}  {r['baseline']} / {target}" if base
                       else f"{'':>12}{'':>9}  {target}"))
    return f"{r['name']:<42}{'':>12}{'':>12}{ratio}  {r.get('ratio_is', r.get('note', ''))}" + (
        f" / {target}" if target else "")


def format_table(results: dict[str, Any]) -> str:
    """The results as a plain-text table."""
    lines = [f"{'measurement':<42}{'ours':>12}{'baseline':>12}{'ratio':>9}  baseline / target"]
    for r in results["rows"]:
        lines.append(table_line(r) + verdict(r))
        if "peer_steps_per_s" in r:
            lines.append(f"{'  peer':<42}{'':>12}{r['peer_steps_per_s']:>10.0f}/s"
                         f"{r['ratio_to_peer']:>9.3f}  {r['peer']}")
    lines.append("")
    lines.append("links  nv  forward_dynamics [us]  pin.aba [us]  ratio")
    for s in results["scaling_links"]:
        lines.append(f"{s['links']:>5} {s['nv']:>3} {s['forward_dynamics_us']:>22.2f} "
                     f"{s['aba_us']:>13.2f} {s['ratio']:>6.2f}")
    lines.append("")
    lines.append("drag_order  lines     strips  forward_dynamics [us]  ratio to pin.aba")
    for s in results["scaling_quadrature"]:
        lines_kind = f"exact {s['segments']:>2}" if s["exact_line_drag"] else "strips  "
        lines.append(f"{s['drag_order']:>10}  {lines_kind} {s['strips']:>7} "
                     f"{s['forward_dynamics_us']:>22.2f} {s['ratio_to_aba']:>17.2f}")
    if results.get("uvms_paper_wall_s") is not None:
        lines.append("")
        lines.append(f"uvms paper (defaults): {results['uvms_paper_wall_s']:.1f} s wall")
    return "\n".join(lines)
