# expect: wbc: error: {file}:2: missing required key 'robot'
duration: 1.0
