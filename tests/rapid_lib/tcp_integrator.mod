MODULE TcpIntegrator
    ! An integrator's program: calibrate the probe TCP in the cup (scTcpCalibCup), show the
    ! result to the operator and write it into the tool on OK (scTcpApply), handle the
    ! calibration errors in its own ERROR handler and carry on with the old tool.
    ! Values of the thesis cell (scenario thesis-irb1600id): the CAD tool Meas_Sphere1
    ! (thesis appendix 7.1), the cup seat at [250, 800, 250] in wobj0.
    PERS tooldata tProbe := [TRUE, [[40.0001, 3, 320],
        [0.983132, -0.00145, 0.176582, 0.0476255]], [1, [0, 0, 100], [1, 0, 0, 0], 0, 0, 0]];
    PERS tooldata tProbeOld := [TRUE, [[40.0001, 3, 320],
        [0.983132, -0.00145, 0.176582, 0.0476255]], [1, [0, 0, 100], [1, 0, 0, 0], 0, 0, 0]];
    ! Taught (ModPos with tProbe): the real ball 20 mm above the cup seat, tool z down.
    PERS robtarget pCupStart := [[253.489, 797.543, 271.236], [0, 0.707107, 0.707107, 0],
        [0, -1, 1, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]];
    ! worst residual accepted, mm
    CONST num tcpMaxErr := 0.3;
    VAR sctcpres tcpRes;
    VAR string lastError := "";

    PROC main()
        CalibrateProbe;
        TPWrite "Program continues";
    ENDPROC

    PROC CalibrateProbe()
        lastError := "";
        ! over the cup first, then straight down to the start
        MoveJ Offs(pCupStart, 0, 0, 50), v200, fine, tProbe;
        MoveL pCupStart, v50, fine, tProbe;
        scTcpCalibCup tProbe, pCupStart, 12, tcpRes \Settle:=1;
        TPWrite "TCP error +/- (2 sigma) x " \Num:=2 * tcpRes.sigma.x;
        scTcpApply tcpRes, tProbe, tProbeOld, tcpMaxErr;
        TPWrite "New TCP " \Pos:=tProbe.tframe.trans;
    ERROR
        ! the robot has backed out of the cup and is stiff; the tool is unchanged
        IF ERRNO = ERR_SC_REJECTED THEN
            lastError := "ERR_SC_REJECTED";
            TPWrite "TCP not changed";
            RETURN;
        ELSEIF ERRNO = ERR_SC_NOCONTACT OR ERRNO = ERR_SC_NOSEAT THEN
            lastError := "ERR_SC_NOCONTACT/NOSEAT";
            TPWrite "Probe not seated: check cup, pCupStart";
            RETURN;
        ELSEIF ERRNO = ERR_SC_TCPRESID THEN
            lastError := "ERR_SC_TCPRESID";
            TPWrite "Residuals too large: clean the cup";
            RETURN;
        ENDIF
        ! anything else (bad arguments, reach, the pendant) goes to the caller
        RAISE;
    ENDPROC
ENDMODULE
