# Tests of scenes/ (issue 3).
