MODULE LocateIntegrator
    ! An integrator's program: find the calibration ball near its nominal place with
    ! scLocateSphere, then measure it with ProbeSphere \ZeroForce taught at the located
    ! centre and fit it; a ball further than the limit is reported, not measured.
    ! Values of the thesis cell (scenario thesis-irb1600id): tool Meas_Sphere2, 5 mm probe,
    ! 10 mm ball, nominal centre [0, 800, 300] in wobj0.
    PERS tooldata tProbe := [TRUE, [[43, -0.17, 320.227],
        [0.983132, -0.00145, 0.176582, 0.0476255]], [1, [0, 0, 100], [1, 0, 0, 0], 0, 0, 0]];
    CONST pos ballNominal := [0, 800, 300];
    ! probe radius + ball radius, mm
    CONST num ballContact := 15;
    VAR pos touches{8};
    VAR pos ballCentre;
    VAR num ballRadius;
    VAR string lastError := "";

    PROC main()
        VAR robtarget pRef;
        VAR robtarget pLocated;

        ! jogged above the ball, probe pointing down: keep that orientation, put the probe
        ! centre ballContact above the nominal centre
        pRef := CRobT(\Tool:=tProbe \WObj:=wobj0);
        pRef.trans := ballNominal;
        pRef.trans.z := ballNominal.z + ballContact;
        pLocated := pRef;
        scLocateSphere tProbe, wobj0, pRef, ballCentre \ContactRadius:=ballContact
            \Located:=pLocated;
        ProbeSphere tProbe, wobj0, pLocated, 8, touches \ContactRadius:=ballContact
            \ZeroForce;
        scFitSphere touches, ballCentre, ballRadius;
        TPWrite "Ball centre " \Pos:=ballCentre;
    ERROR
        ! scLocateSphere has backed out to free air and switched soft servo off
        IF ERRNO = ERR_SC_NOCONTACT THEN
            lastError := "ERR_SC_NOCONTACT";
            TPWrite "No ball within 9 mm of nominal";
            RETURN;
        ENDIF
        ! anything else (an obstacle, bad arguments, reach) goes to the caller
        RAISE;
    ENDPROC
ENDMODULE
