# expect: wbc: error: {file}:2: expected a mapping of keys at top level (key: value lines), got a list
- robot: exo12
- duration: 1.0
