"""Distribution strategies: from the ICP layer's wrench to joint torques."""
