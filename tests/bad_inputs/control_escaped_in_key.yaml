# expect: wbc: error: {file}:4: control character U+0000 (NUL) in a key; remove it
robot: exo12
duration: 1.0
"dura\0tion": 1.0
