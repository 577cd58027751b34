// golden: program=Main
ORGANIZATION_BLOCK "Main"
   VAR_TEMP start : Bool; END_VAR
BEGIN
   #start := %DB1.DBX0.0;
END_ORGANIZATION_BLOCK
