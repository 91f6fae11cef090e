"""The paper's instantaneous-capture-point (ICP) balance layer: geometry, LIP/ICP, cases, α."""
