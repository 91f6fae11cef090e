# expect: wbc: error: {file}:4: name: control character U+001B (ESC) in a text; remove it
robot: exo12
duration: 1.0
name: "stand\epush"
