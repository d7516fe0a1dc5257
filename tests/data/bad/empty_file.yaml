# expect: expected a map of scenario keys, found an empty file
