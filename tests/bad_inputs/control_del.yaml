# expect: wbc: error: {file}:4: control character U+007F (DEL) at column 10; YAML allows only tabs, line breaks and printable characters
robot: exo12
duration: 1.0
name: del
