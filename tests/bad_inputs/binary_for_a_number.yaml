# expect: wbc: error: {file}:3: duration: expected a number > 0, got b'hello'
robot: exo12
duration: !!binary aGVsbG8=
