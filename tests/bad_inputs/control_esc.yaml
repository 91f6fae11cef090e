# expect: wbc: error: {file}:4: control character U+001B (ESC) at column 7; YAML allows only tabs, line breaks and printable characters
robot: exo12
duration: 1.0
name: [31mred
