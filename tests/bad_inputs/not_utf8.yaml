# expect: wbc: error: {file}: not a UTF-8 text file (invalid continuation byte)
robot: exo12
duration: 1.0
name: café
