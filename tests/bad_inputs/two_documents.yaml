# expect: wbc: error: {file}:4: YAML syntax error: expected a single document in the stream but found another document
robot: exo12
duration: 1.0
---
robot: talos_legs
