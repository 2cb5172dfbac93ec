MODULE FlowIntegrator
    ! An integrator's program: correct the fixture's work object with scCalibrate (the probe
    ! TCP in the cup first, then the four reference spheres, the verification sphere V1),
    ! handle the calibration's errors in its own ERROR handler and carry on with the old tool
    ! and work object. Values of the default scenario fixture-irb1600id: the CAD tool
    ! Meas_Sphere1 (thesis appendix 7.1), the fixture "plate" (its CAD uframe and oframe) and
    ! its spheres' CAD centres in the object frame.
    PERS tooldata tProbe := [TRUE, [[40.0001, 3, 320],
        [0.983132, -0.00145, 0.176582, 0.0476255]], [1, [0, 0, 100], [1, 0, 0, 0], 0, 0, 0]];
    PERS tooldata tProbeOld := [TRUE, [[40.0001, 3, 320],
        [0.983132, -0.00145, 0.176582, 0.0476255]], [1, [0, 0, 100], [1, 0, 0, 0], 0, 0, 0]];
    PERS wobjdata wPlate := [FALSE, TRUE, "", [[0, 800, 150], [0.707107, 0, 0, 0.707107]],
        [[20, 20, 10], [1, 0, 0, 0]]];
    PERS wobjdata wPlateOld := [FALSE, TRUE, "", [[0, 800, 150], [0.707107, 0, 0, 0.707107]],
        [[20, 20, 10], [1, 0, 0, 0]]];
    ! CAD centres of the reference spheres R1..R4 and of V1, in wPlate's object frame, mm
    CONST pos posSpheres{4} := [[-140, 100, 60], [-130, -120, 100], [80, -130, 80],
        [90, 90, 130]];
    CONST pos posVerify := [0, -40, 40];
    ! Taught (ModPos with tProbe): 60 mm above sphere R1, tool z down; only its orientation
    ! and configuration are used.
    PERS robtarget pTeach := [[-116.511, 677.543, 281.236], [0, -0.707107, -0.707107, 0],
        [1, 0, 2, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]];
    ! Taught (ModPos with tProbe): the real ball 20 mm above the cup seat, tool z down.
    PERS robtarget pCupStart := [[253.489, 797.543, 271.236], [0, 0.707107, 0.707107, 0],
        [0, -1, 1, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]];
    VAR scflowres flowRes;
    ! the run's log, known as soon as it is open: the file to look at after an error
    VAR string flowLog := "";
    VAR string lastError := "";

    PROC main()
        CalibrateFixture;
        TPWrite "Program continues";
    ENDPROC

    PROC CalibrateFixture()
        lastError := "";
        scCalibrate tProbe, tProbeOld, wPlate, wPlateOld, posSpheres, 4, pTeach, flowRes
            \TcpStart:=pCupStart \TcpCup \VerifyAt:=posVerify \Settle:=1 \LogFile:=flowLog;
    ERROR
        ! the robot stands stiff, tool and work object are unchanged, the log has the details
        ! (the pendant said which sphere to check); its name, to send it on
        IF flowLog <> "" TPWrite flowLog;
        IF ERRNO = ERR_SC_REJECTED THEN
            lastError := "ERR_SC_REJECTED";
            TPWrite "Work object not changed";
            RETURN;
        ELSEIF ERRNO = ERR_SC_NOCONTACT OR ERRNO = ERR_SC_MISMATCH THEN
            lastError := "ERR_SC_NOCONTACT/MISMATCH";
            TPWrite "A sphere is missing or moved";
            RETURN;
        ELSEIF ERRNO = ERR_SC_VERIFY OR ERRNO = ERR_SC_WOBJRESID THEN
            lastError := "ERR_SC_VERIFY/WOBJRESID";
            TPWrite "Not accurate enough: clean the spheres";
            RETURN;
        ENDIF
        ! anything else (arguments, reach, the pendant) goes to the caller
        RAISE;
    ENDPROC
ENDMODULE
