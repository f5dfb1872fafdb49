#:os__parameters:
?    sn" e ac:
     ~