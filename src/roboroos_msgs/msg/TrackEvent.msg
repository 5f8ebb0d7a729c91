# Something the tracker wants a human to know about one or two tracks.
uint8 NEW_TRACK=0
uint8 LOST_TRACK=1
uint8 SUSPECTED_SWAP=2   # two of our identical robots came close; identities may be exchanged
uint8 SWAP_RECOVERED=3   # identities were re-assigned (or confirmed) from commanded motion
uint8 kind
uint8 team
uint8[] ids
string detail
