# expect: wbc: error: {file}:4: stance.stagger: must be 0 for layout 'side_by_side', got 0.05; use layout: staggered for a forward offset
robot: exo12
duration: 1.0
stance: {layout: side_by_side, stagger: 0.05}
