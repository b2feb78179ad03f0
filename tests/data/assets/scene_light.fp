!!ARBfp1.0
# A test fragment program (only read as text by the scene tests).
MOV result.color, fragment.color;
END
