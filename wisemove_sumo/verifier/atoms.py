"""Atom tables: an order of atom names, and the bitmask of one state's truth values in that order."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from itertools import compress
from operator import itemgetter

from wisemove_sumo.errors import ConfigError, MissingAtomError

Bits = int
"""One state's atoms as a bitmask: bit i is the truth of the table's i-th atom."""

BitReader = Callable[[Mapping[str, bool]], Bits]
"""Reads a mapping of atom name -> bool into a bitmask."""


def bit_reader(names: Sequence[str], weights: Sequence[int]) -> BitReader:
    """Return a function that ORs `weights[i]` into the mask for each true `names[i]`.

    Missing names raise `MissingAtomError` (a `KeyError`) naming the atom.
    """
    if not names:
        return lambda mapping: 0
    if len(names) == 1:
        name, weight = names[0], weights[0]

        def read_one(mapping: Mapping[str, bool]) -> Bits:
            try:
                return weight if mapping[name] else 0
            except KeyError:
                raise MissingAtomError(name) from None

        return read_one
    getter = itemgetter(*names)
    weights = tuple(weights)

    def read(mapping: Mapping[str, bool]) -> Bits:
        # itemgetter and compress run in C: about 0.5 us for 20 atoms.
        try:
            return sum(compress(weights, getter(mapping)))
        except KeyError as error:
            raise MissingAtomError(error.args[0]) from None

    return read


class AtomTable:
    """An order of atom names shared by the world and the monitors, and the bitmask builder for it."""

    __slots__ = ("_bit", "bits", "names")

    def __init__(self, names: Sequence[str]) -> None:
        """Fix the atom order.

        Args:
            names: Distinct atom names; the i-th is bit i of a bitmask.

        Raises:
            ConfigError: If a name repeats.
        """
        self.names: tuple[str, ...] = tuple(names)
        repeated = [name for name, count in Counter(self.names).items() if count > 1]
        if repeated:
            raise ConfigError(f"atom table names {repeated[0]!r} twice, names={self.names}; list each atom once")
        self._bit = {name: 1 << i for i, name in enumerate(self.names)}
        self.bits: BitReader = bit_reader(self.names, [1 << i for i in range(len(self.names))])
        """Return the bitmask of a mapping atom name -> bool that has every atom of the table."""

    def __reduce__(self) -> tuple:
        return AtomTable, (self.names,)

    def bit(self, name: str) -> Bits:
        """Return the bit of atom `name`.

        Raises:
            MissingAtomError: If the table has no such atom.
        """
        try:
            return self._bit[name]
        except KeyError:
            raise MissingAtomError(name, where=f"the atom table {self.names}", fix="add it to the names") from None
