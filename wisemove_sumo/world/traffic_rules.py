"""The traffic rules a world monitors, as LTL on its atoms, and who broke one.

The rule set is a function of the world. The packaged networks monitor the paper's phi1-phi3
(`predicates.TRAFFIC_RULES`) with phi2 split in two; every other junction also the two rules a
general junction needs (docs/junctions.md, "The rules at any junction"):

* **phi2's parts.** phi2 `G(in_intersection => intersection_is_clear)` breaks at the first step the
  ego is in a junction that is not clear. The step before, the ego was either outside (then it
  entered a junction that was not clear: its own move broke the rule, `phi2_ego`) or already
  inside (then another vehicle came in while it crossed: `phi2_other`). At the first step of a
  trace there is no step before: a trace that starts shared counts against the ego. The two parts
  together are phi2 (each trace breaking phi2 breaks exactly one of them, at the same step), so the
  episode ends where it did; the verifier says which part broke, and with it who broke the rule.
  Both are safety properties that `finish()` judges right: no strong `X` is left pending at the end.
* **stop_at_red**: the ego does not pass the stop line on red: until it first enters the junction,
  a step on which its link shows `r` or `u` and it is not in the junction is not followed by one on
  which it is (`red_light` is read at the step the ego's move starts from; yellow is not red).
* **yield_to_priority**: likewise for a foe with priority inside the critical gap
  (`priority_foe_in_gap`): the ego does not enter while one can reach its conflict area within the gap.

Both judge only the ego's first entry (`_until_first_entry`): the stop line is passed once. A
junction that netconvert joined from several nodes (`--junctions.join`, OSM's divided roads) can
have a concave surface that a long path through it leaves and enters again, still on its internal
lanes, far past the stop line; its light may have turned red meanwhile (it was green at the line).
Judged at every entry, that re-entry broke `stop_at_red` (docs/junctions.md, "Joined clusters").

Order matters only for the name an episode reports when two rules break at one step: the first
broken in `properties` order. The packaged order is the paper's (phi1, phi2, phi3); at any other
junction the red and gap rules come before phi3, so a red-light pass without the way is reported as
the red-light pass it is.
"""

from __future__ import annotations

from wisemove_sumo.world.predicates import ALL_ATOMS, ATOMS, PHI1, PHI3

PHI2_EGO = (
    "(in_intersection => intersection_is_clear)"
    " and G((X(in_intersection and not intersection_is_clear)) => in_intersection)"
)
"""phi2's ego part: the junction is never shared at a step the ego was not in it at the step before
(it entered a junction that was not clear), nor at the first step."""
PHI2_OTHER = "G(in_intersection => not X(in_intersection and not intersection_is_clear))"
"""phi2's others' part: while the ego is in the junction, the next step does not share it (another
vehicle came in, or came into its path, while the ego crossed)."""


def _until_first_entry(atom: str) -> str:
    """No step with `atom` outside the junction is followed by one inside it, judged up to the ego's
    first step inside (a weak until, `(G p) or (p U in_intersection)`: a trace that never enters
    must keep `p` throughout; one that does is not judged after it)."""
    guard = f"(({atom} and not in_intersection) => not X in_intersection)"
    return f"(G {guard}) or ({guard} U in_intersection)"


STOP_AT_RED = _until_first_entry("red_light")
"""Do not pass the stop line on red (`r`, `u`)."""
YIELD_TO_PRIORITY = _until_first_entry("priority_foe_in_gap")
"""Do not enter before a foe with priority that is within the critical gap."""

PACKAGED_PROPERTIES: dict[str, str] = {"phi1": PHI1, "phi2_ego": PHI2_EGO, "phi2_other": PHI2_OTHER, "phi3": PHI3}
"""What the world monitors on the packaged networks: phi1-phi3, phi2 as its two parts."""
JUNCTION_PROPERTIES: dict[str, str] = {
    "phi1": PHI1,
    "phi2_ego": PHI2_EGO,
    "phi2_other": PHI2_OTHER,
    "stop_at_red": STOP_AT_RED,
    "yield_to_priority": YIELD_TO_PRIORITY,
    "phi3": PHI3,
}
"""What the world monitors at any other junction."""

RULE_OF_PART: dict[str, str] = {"phi2_ego": "phi2", "phi2_other": "phi2"}
"""A monitored part -> the rule it is part of (a property not here is a rule of its own)."""
OTHERS_PARTS = frozenset({"phi2_other"})
"""The parts another vehicle breaks (reported like an other-at-fault collision, not as the ego's)."""
REASONS: dict[str, str] = {"phi2_ego": "ego_entered_occupied_junction", "phi2_other": "other_entered_after_ego"}
"""Why a part broke, as the metrics name it (a rule of its own: `ego_broke_<rule>`)."""


def monitored_properties(packaged: bool) -> dict[str, str]:
    """The properties a world monitors: `PACKAGED_PROPERTIES` on a packaged network, else
    `JUNCTION_PROPERTIES`."""
    return PACKAGED_PROPERTIES if packaged else JUNCTION_PROPERTIES


def atom_names(packaged: bool) -> tuple[str, ...]:
    """The atoms a world computes and its monitors read, in bit order: the paper's `ATOMS` on a
    packaged network (its recordings and observations unchanged), `ALL_ATOMS` at any other."""
    return ATOMS if packaged else ALL_ATOMS


def rule_of(prop: str) -> str:
    """The rule a monitored property belongs to (`phi2_other` -> `phi2`; `phi1` -> `phi1`)."""
    return RULE_OF_PART.get(prop, prop)


def attribute_violation(prop: str) -> tuple[str, str]:
    """Who broke the monitored property `prop` (the one whose verdict went false first): ("ego" |
    "other", reason). Only a part of `OTHERS_PARTS` is another's doing."""
    by = "other" if prop in OTHERS_PARTS else "ego"
    return by, REASONS.get(prop, f"ego_broke_{rule_of(prop)}")
