"""Right of way at any junction of a SUMO network, read from SUMO's own junction logic."""
