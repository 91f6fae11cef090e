# expect: wbc: error: {file}:4: YAML syntax error: could not determine a constructor for the tag 'tag:yaml.org,2002:python/object/apply:os.system'
robot: exo12
duration: 1.0
stance: !!python/object/apply:os.system ['echo hi']
