# expect: wbc: error: {file}:5: its aliases expand to lists and mappings nested more than 32 levels deep
robot: exo12
duration: 1.0
a0: &a0 [[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]
a1: &a1 [[[[[[[[[[[[[[[[[[[[*a0]]]]]]]]]]]]]]]]]]]]
