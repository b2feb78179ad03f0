!!ARBfp1.0
# line 2
TEMP color;
MOV color, fragment.color;
MOVE result.color, color;
END
