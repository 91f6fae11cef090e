# expect: wbc: error: {file}:4: YAML syntax error: could not determine a constructor for the tag 'tag:yaml.org,2002:python/name:os.system'
robot: exo12
duration: 1.0
controller: !!python/name:os.system
