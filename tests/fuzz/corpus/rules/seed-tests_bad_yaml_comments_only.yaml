# expect: 65 :1:1: error: file is empty
# This file has only comments: it is as empty as a file without bytes.
