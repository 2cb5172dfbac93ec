MODULE FixtureProgram
    ! Copyright (c) 2026 the SphereCal contributors; MIT licence (LICENSE in the repository).
    !
    ! An offline program for the fixture "plate" of the demo's cell (scenario
    ! fixture-irb1600id), as an offline programming system writes it: every target comes from
    ! the fixture's CAD, in the object frame of wobjFixture (uframe: the plate's CAD pose,
    ! oframe: the part on it). It runs where CAD meant only while wobjFixture holds where the
    ! plate really stands; scCalibrate (SphereCal's rapid/scFlow.mod) corrects the uframe.
    ! The demo (reference/spherecal/demo.py) runs it in the CAD work object and in the
    ! corrected one and measures the true TCP at each target.
    !
    ! main          every target in turn, then up to the travel height
    ! GoTarget i    up to the travel height, over target i, straight down to it (stiff, fine)
    ! Needs no other module. Motion errors (reach, configuration) go to the caller.

    ! the probe as its drawing has it (the calibration writes the TCP)
    PERS tooldata tProbe := [TRUE, [[40.0001, 3, 320],
        [0.983132, -0.00145, 0.176582, 0.0476255]], [1, [0, 0, 100], [1, 0, 0, 0], 0, 0, 0]];
    ! the plate in CAD: uframe in world (x along world y), oframe of the part on it
    PERS wobjdata wobjFixture := [FALSE, TRUE, "", [[0, 800, 150],
        [0.70710678, 0, 0, 0.70710678]], [[20, 20, 10], [1, 0, 0, 0]]];
    ! The targets: the probe centre 20 mm above touching each sphere (sphere radius 10 mm +
    ! probe radius 5 mm + 20 mm over its CAD centre), tool z down; one per sphere, in the
    ! order of targetNames; robconf as the robot has it there (ModPos in a simulation).
    CONST robtarget pTargets{5} := [
        [[-140, 100, 95], [0, 1, 0, 0], [1, 0, 2, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]],
        [[-130, -120, 135], [0, 1, 0, 0], [0, -1, 1, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]],
        [[80, -130, 115], [0, 1, 0, 0], [0, -1, 1, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]],
        [[90, 90, 165], [0, 1, 0, 0], [1, 0, 2, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]],
        [[0, -40, 75], [0, 1, 0, 0], [0, -1, 1, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]]];
    CONST string targetNames{5} := ["over R1", "over R2", "over R3", "over R4", "over V1"];
    ! travel height in the object frame, mm: 50 mm above the highest target
    CONST num travelZ := 215;

    PROC main()
        FOR i FROM 1 TO Dim(pTargets, 1) DO
            GoTarget i;
        ENDFOR
        LeaveUp;
    ENDPROC

    PROC GoTarget(num Index)
        VAR robtarget pOver;

        LeaveUp;
        pOver := pTargets{Index};
        pOver.trans.z := travelZ;
        MoveL pOver, v200, fine, tProbe \WObj:=wobjFixture;
        MoveL pTargets{Index}, v50, fine, tProbe \WObj:=wobjFixture;
    ENDPROC

    ! Straight up to the travel height from wherever the robot stands below it.
    LOCAL PROC LeaveUp()
        VAR robtarget pHere;

        pHere := CRobT(\Tool:=tProbe \WObj:=wobjFixture);
        IF pHere.trans.z < travelZ THEN
            pHere.trans.z := travelZ;
            MoveL pHere, v200, fine, tProbe \WObj:=wobjFixture;
        ENDIF
    ENDPROC
ENDMODULE
