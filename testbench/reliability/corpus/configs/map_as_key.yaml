# A map where a key's name belongs.
? {a: 1}
: 2
