"""The paper's experiments (its section 4) as resumable protocols that write results/."""
