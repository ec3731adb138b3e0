# The CAF actor runtime arrives with the actor-runtime issue; nothing is built here yet.
