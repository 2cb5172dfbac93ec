MODULE WobjIntegrator
    ! An integrator's program: correct the fixture's uframe from four measured sphere centres
    ! (scWobjCorrect), show the correction to the operator and write it on OK (scWobjApply),
    ! handle the errors in its own ERROR handler and carry on with the old work object.
    ! The centres would come from ProbeSphere + scFitSphere (their sigma from scsphfit.sigma);
    ! here they are given, as a fixture 3 mm and 0.3 deg off its CAD place would give them.
    PERS wobjdata wFixture := [FALSE, TRUE, "", [[900, -300, 400], [1, 0, 0, 0]],
        [[0, 0, 0], [1, 0, 0, 0]]];
    PERS wobjdata wFixtureOld := [FALSE, TRUE, "", [[900, -300, 400], [1, 0, 0, 0]],
        [[0, 0, 0], [1, 0, 0, 0]]];
    ! CAD centres of the reference spheres in the fixture's object frame, mm
    CONST pos posCad{4} := [[0, 0, 0], [220, 10, 30], [200, 240, -20], [-10, 230, 60]];
    ! measured centres in world, and their 1-sigma
    PERS pos posMeasured{4} := [[902, -301, 400.5], [1121.9564, -290.1729, 430.5327],
        [1100.9928, -60.1027, 381.2554], [891.0371, -71.2335, 461.2222]];
    PERS pos posSigma{4} := [[0.01, 0.01, 0.015], [0.01, 0.01, 0.015], [0.01, 0.01, 0.015],
        [0.01, 0.01, 0.015]];
    VAR scwobjres wobjRes;
    VAR string lastError := "";

    PROC main()
        CorrectFixture;
        TPWrite "Program continues";
    ENDPROC

    PROC CorrectFixture()
        VAR num first;
        VAR num second;
        VAR num diff;

        lastError := "";
        ! before any probing: a CAD set that cannot fix a frame is refused here
        scWobjCheckNominal posCad, 4;
        ! ... probe and fit the four spheres into posMeasured, posSigma ...
        scWobjCorrect wFixture, posCad, posMeasured, 4, wobjRes \Sigma:=posSigma;
        TPWrite "u95 mm " \Num:=wobjRes.u95Pos;
        scWobjApply wobjRes, wFixture, wFixtureOld;
        TPWrite "New uframe " \Pos:=wFixture.uframe.trans;
    ERROR
        ! nothing has been written to wFixture
        IF ERRNO = ERR_SC_REJECTED THEN
            lastError := "ERR_SC_REJECTED";
            TPWrite "Work object not changed";
            RETURN;
        ELSEIF ERRNO = ERR_SC_MISMATCH THEN
            lastError := "ERR_SC_MISMATCH";
            scWobjWorstPair posCad, posMeasured, 4, first, second, diff;
            TPWrite "Check spheres " + NumToStr(first, 0) + " and " + NumToStr(second, 0);
            RETURN;
        ELSEIF ERRNO = ERR_SC_WOBJRESID THEN
            lastError := "ERR_SC_WOBJRESID";
            TPWrite "Residuals too large: clean spheres";
            RETURN;
        ENDIF
        ! anything else (bad arguments, a collinear CAD set, the pendant) goes to the caller
        RAISE;
    ENDPROC
ENDMODULE
