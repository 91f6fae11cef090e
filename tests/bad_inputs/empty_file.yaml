# expect: wbc: error: {file}: the file is empty; expected a mapping of keys at top level
