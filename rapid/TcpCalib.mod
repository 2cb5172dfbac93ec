MODULE TcpCalib(SYSMODULE, NOSTEPIN)
    ! Copyright (c) 2026 the SphereCal contributors; MIT licence (LICENSE in the repository).
    !
    ! SphereCal TcpCalib: calibrate the probe TCP (the ball centre in the flange frame) from
    ! flange poses that hold the ball at one fixed point: seated in a conical cup
    ! (scTcpCalibCup), or the centre of the reference sphere measured with ProbeSphere at
    ! several tool orientations (scTcpCalibSphere). Solves the pivot problem
    ! [R_i  -I] [tcp; point] = -o_i by least squares (LinAlgQR); applying the result to the
    ! tooldata is a separate, operator-confirmed step (scTcpApply). Needs LinAlgQR, scProbe
    ! (ERR_SC_NOCONTACT, ERR_SC_EARLYCONTACT, ProbeSphere, the soft-servo helpers scSoftOn,
    ! scSoftStop, scSoftBackOut, scSoftRetreat, scSoftStiffen) and SphereFit (scFitSphere).
    !
    ! Public:
    !   scTcpSolve Flange, Count, Result
    !   scTcpCalibCup Tool, Start, Poses, Result [\Tilt] [\Azimuths] [\Spins] [\Height] [\Push]
    !       [\Softness] [\Settle] [\Travel] [\Approach] [\SeatTol] [\FreeTol] [\Passes]
    !       [\Relax]
    !   scTcpCalibSphere Tool, Reference, Orientations, Result [\Tilt] [\Azimuths] [\Spins]
    !       [\ContactRadius] [\Touches] [\Cap] [\Standoff] [\Push] [\Settle] [\Softness]
    !       [\Passes]
    !   scTcpApply Result, Tool, Backup, MaxErr [\MaxUncert]
    !   scTcpBookErrors    books the errors below (and those of scProbe, SphereFit, LinAlgQR)
    !   RECORD sctcpres    tcp, point, meanErr, maxErr, maxIndex, sigma, k2, poses
    !   CONST SC_TCP_MAXPOSES, SC_TCP_MAXTILT, SC_TCP_SPINSPAN, SC_TCP_MAXGAIN, SC_TCP_UILINE
    !   The pattern (docs/api.md, TcpCalib): pose j = 0..N-1 tilts the tool z by Tilt towards
    !   azimuth 360 * (j MOD Azimuths) / Azimuths and spins it about its own z by the
    !   ((j DIV Azimuths) MOD Spins)-th of Spins angles spread over SC_TCP_SPINSPAN (azimuths
    !   first: of the orders tried it fixes the weakest TCP axis best at every N, see
    !   docs/api.md); every rotation keeps the probe centre in place.
    !   Pass 1 (of Passes > 1) uses the tilts only, at half the Tilt, about the Tool's TCP;
    !   later passes turn about the TCP and point of the pass before, so the ball stays over
    !   the seat.
    !   RECORDs sctcpargs and sctcpsph are internal (the resolved arguments), not the API.
    !
    ! Safety: scTcpCalibCup moves between poses stiff, with the ball Height above the seat
    ! (clear of the cup); soft servo is on only for the push along the cup axis and the
    ! back-out to the hover point; both end at stop points that wait a bounded time (as in
    ! scProbe); soft servo goes off after the back-out has been checked to arrive.
    ! scTcpCalibSphere travels stiff between top outer points in free air; its soft servo is
    ! ProbeSphere's (on for the touches only, off on every exit of ProbeSphere). Every exit
    ! path (normal, ERROR, UNDO) switches soft servo off; neither method writes the tooldata.
    ! A target out of reach is the motion instruction's error (docs/api.md, TcpCalib). The
    ! pattern turns the wrist out of the taught
    ! target's quadrants: both methods run with ConfL \Off (nearest configuration) and switch
    ! ConfL \On on every exit path (they cannot read the caller's setting: they leave it On,
    ! the controller's default; docs/rapid-assumptions.md, z5).
    !
    ! Errors RAISEd to the caller (see docs/api.md):
    !   ERR_SC_FEWPOSES   fewer than 3 poses (Count, Poses, Orientations; a Result's poses)
    !   ERR_SC_RANKDEF    (LinAlgQR) the poses do not fix the TCP: all about one axis, or
    !                     a TCP gain above SC_TCP_MAXGAIN (poses nearly about one axis)
    !   ERR_SC_BADARG     (LinAlgQR) an argument out of range, before any motion
    !   ERR_SC_NOCONTACT  (scProbe) the push reached its end without contact
    !   ERR_SC_NOSEAT     contact, but the probe centre more than SeatTol from the seat
    !   ERR_SC_EARLYCONTACT (scProbe) a back-out held on the way out; ProbeSphere's faults
    !   ERR_SC_TCPRESID   scTcpApply: Result.maxErr above MaxErr, or k2 * sigma above
    !                     MaxUncert on an axis (nothing shown or written)
    !   ERR_SC_REJECTED   (LinAlgQR) scTcpApply: the operator answered Cancel (nothing
    !                     written)
    !   Errors of the motion instructions and of the pendant are passed on unchanged, with
    !   soft servo off and (after a push) the probe backed out to the hover point.

    ! Most poses: scLsqSolve takes at most SC_LSQ_MAXROWS = 100 rows, 3 per pose
    ! (tests/rapid_lib/test_library_rules.py keeps them in order).
    CONST num SC_TCP_MAXPOSES := 33;
    ! Steepest tilt, degrees: the 45 deg cone of the cups keeps the stem clear below it.
    CONST num SC_TCP_MAXTILT := 40;
    ! The spin angles of the pattern spread over -SPINSPAN / 2 .. +SPINSPAN / 2, degrees.
    CONST num SC_TCP_SPINSPAN := 180;
    ! Tilt of the first of several passes, in Tilts: the TCP error moves the ball by less
    ! while the TCP is still unknown (docs/api.md, TcpCalib, Passes).
    LOCAL CONST num COARSE := 0.5;
    ! Relaxations per seat by default, and at most (docs/api.md, TcpCalib, Accuracy).
    LOCAL CONST num DEFAULT_RELAX := 0;
    LOCAL CONST num MAXRELAX := 5;
    ! Longest line of the scTcpApply dialog (docs/rapid-assumptions.md, z7).
    CONST num SC_TCP_UILINE := 40;
    ! Weakest accepted TCP gain, mm of TCP per mm of residual scatter (sqrt of a TCP diagonal
    ! of (A^T A)^-1): the default pattern has 0.30/0.30/0.68, poses about one axis thousands
    ! (docs/api.md, scTcpSolve).
    CONST num SC_TCP_MAXGAIN := 10;

    VAR errnum ERR_SC_FEWPOSES := -1;
    VAR errnum ERR_SC_NOSEAT := -1;
    VAR errnum ERR_SC_TCPRESID := -1;

    RECORD sctcpres
        ! probe ball centre in the flange (tool0) frame, mm
        pos tcp;
        ! the fixed point in wobj0: the cup seat, or the sphere centre, mm
        pos point;
        ! mean residual |R_i * tcp + o_i - point| over the poses, mm
        num meanErr;
        ! largest residual, mm, and its pose
        num maxErr;
        num maxIndex;
        ! 1-sigma uncertainty of tcp per flange axis, mm
        pos sigma;
        ! coverage factor: +/- k2 * sigma ~ 95.45 % (Student-t, 3N - 6 dof), -1 if none
        num k2;
        ! number of poses used (N)
        num poses;
    ENDRECORD

    ! The arguments of one scTcpCalibCup call after their defaults (docs/api.md, scTcpCalibCup).
    RECORD sctcpargs
        num tilt;
        num azimuths;
        num spins;
        num height;
        num push;
        num softness;
        num settle;
        speeddata vTravel;
        speeddata vApproach;
        num seatTol;
        num tolFree;
        num passes;
        num relax;
    ENDRECORD

    ! scTcpCalibSphere's own arguments after their defaults (docs/api.md, scTcpCalibSphere).
    RECORD sctcpsph
        num radContact;
        num touches;
        num cap;
        num standoff;
    ENDRECORD

    ! Book the errors of TcpCalib, scProbe, SphereFit and LinAlgQR when still -1
    ! (docs/rapid-assumptions.md, u).
    PROC scTcpBookErrors()
        IF ERR_SC_FEWPOSES = -1 BookErrNo ERR_SC_FEWPOSES;
        IF ERR_SC_NOSEAT = -1 BookErrNo ERR_SC_NOSEAT;
        IF ERR_SC_TCPRESID = -1 BookErrNo ERR_SC_TCPRESID;
        scProbeBookErrors;
        scFitBookErrors;
    ENDPROC

    ! The pivot problem over Flange{1..Count} (flange poses in world, one fixed point held):
    ! Result gets the TCP, the point, the residuals and the uncertainties; on an error it is
    ! left as it was.
    PROC scTcpSolve(pose Flange{*}, num Count, INOUT sctcpres Result)
        VAR num a{SC_LSQ_MAXROWS, SC_LSQ_MAXCOLS};
        VAR num b{SC_LSQ_MAXROWS};
        VAR num x{SC_LSQ_MAXCOLS};
        VAR num diagInv{SC_LSQ_MAXCOLS};
        VAR num resNorm;
        VAR pos posMeanOrigin;
        VAR pos posPoint;
        VAR sctcpres resSolved;

        scTcpBookErrors;
        CheckCount Count, Dim(Flange, 1);
        posMeanOrigin := MeanOrigin(Flange, Count);
        FOR i FROM 1 TO Count DO
            PoseRows Flange{i}, posMeanOrigin, i, a, b;
        ENDFOR
        scLsqSolve a, b, 3 * Count, 6, x \ResNorm:=resNorm \DiagInv:=diagInv;
        CheckGain diagInv;
        resSolved.tcp := [x{1}, x{2}, x{3}];
        posPoint := [x{4}, x{5}, x{6}];
        resSolved.point := posMeanOrigin + posPoint;
        Residuals Flange, Count, posMeanOrigin, posPoint, resSolved;
        Uncertainty Count, resNorm, diagInv, resSolved;
        Result := resSolved;
    ENDPROC

    ! ERR_SC_RANKDEF when a TCP axis is too weakly fixed: its gain sqrt(diagInv) (mm of TCP
    ! per mm of residual scatter) above SC_TCP_MAXGAIN; poses nearly about one axis.
    LOCAL PROC CheckGain(num diagInv{*})
        FOR j FROM 1 TO 3 DO
            IF diagInv{j} > SC_TCP_MAXGAIN * SC_TCP_MAXGAIN RAISE ERR_SC_RANKDEF;
        ENDFOR
    ENDPROC

    ! A pose count: an integer, at most the array, 3..SC_TCP_MAXPOSES.
    LOCAL PROC CheckCount(num count, num capacity)
        IF count <> Trunc(count) OR count > capacity RAISE ERR_SC_BADARG;
        IF count < 3 RAISE ERR_SC_FEWPOSES;
        IF count > SC_TCP_MAXPOSES RAISE ERR_SC_BADARG;
    ENDPROC

    ! Mean flange origin, summed relative to pose 1 (keeps float32 digits far from 0).
    LOCAL FUNC pos MeanOrigin(pose Flange{*}, num n)
        VAR pos sum := [0, 0, 0];

        FOR i FROM 1 TO n DO
            sum := sum + (Flange{i}.trans - Flange{1}.trans);
        ENDFOR
        RETURN Flange{1}.trans + (1 / n) * sum;
    ENDFUNC

    ! Rows 3i-2..3i: [R_i  -I] [tcp; point - mean] = -(o_i - mean), mean: posMeanOrigin.
    LOCAL PROC PoseRows(pose f, pos posMeanOrigin, num i, INOUT num a{*,*}, INOUT num b{*})
        VAR pos col{3};
        VAR pos o;
        VAR num r;

        col{1} := Rotate(f.rot, [1, 0, 0]);
        col{2} := Rotate(f.rot, [0, 1, 0]);
        col{3} := Rotate(f.rot, [0, 0, 1]);
        o := f.trans - posMeanOrigin;
        r := 3 * i - 2;
        FOR j FROM 1 TO 3 DO
            a{r, j} := col{j}.x;
            a{r + 1, j} := col{j}.y;
            a{r + 2, j} := col{j}.z;
        ENDFOR
        FOR k FROM 0 TO 2 DO
            FOR j FROM 4 TO 6 DO
                a{r + k, j} := 0;
            ENDFOR
            a{r + k, 4 + k} := -1;
        ENDFOR
        b{r} := -o.x;
        b{r + 1} := -o.y;
        b{r + 2} := -o.z;
    ENDPROC

    ! v turned by the rotation q.
    LOCAL FUNC pos Rotate(orient q, pos v)
        RETURN PoseVect([[0, 0, 0], q], v);
    ENDFUNC

    ! The inverse rotation of the unit quaternion q (its conjugate).
    LOCAL FUNC orient Conj(orient q)
        RETURN [q.q1, -q.q2, -q.q3, -q.q4];
    ENDFUNC

    ! Residual |R_i tcp + o_i - point| of every pose: mean, largest and its pose.
    LOCAL PROC Residuals(pose Flange{*}, num n, pos posMeanOrigin, pos posPoint,
        INOUT sctcpres Result)
        VAR num resid;
        VAR num sum := 0;

        Result.maxErr := -1;
        FOR i FROM 1 TO n DO
            resid := VectMagn(Rotate(Flange{i}.rot, Result.tcp)
                + (Flange{i}.trans - posMeanOrigin) - posPoint);
            sum := sum + resid;
            IF resid > Result.maxErr THEN
                Result.maxErr := resid;
                Result.maxIndex := i;
            ENDIF
        ENDFOR
        Result.meanErr := sum / n;
        Result.poses := n;
    ENDPROC

    ! 1-sigma of the TCP: s * sqrt(diag((A^T A)^-1)), s^2 = |r|^2 / (3n - 6), and k2.
    LOCAL PROC Uncertainty(num n, num resNorm, num diagInv{*}, INOUT sctcpres Result)
        VAR num dof;
        VAR num scatter;

        dof := 3 * n - 6;
        scatter := resNorm / Sqrt(dof);
        Result.sigma := [scatter * Sqrt(diagInv{1}), scatter * Sqrt(diagInv{2}),
            scatter * Sqrt(diagInv{3})];
        Result.k2 := scLsqCoverage(dof);
    ENDPROC

    ! Write Result.tcp into Tool after the operator accepted it on the pendant (old, new,
    ! delta); Backup gets the old Tool first. Refused before anything is shown: a Result of
    ! fewer than 3 poses, one whose largest residual is above MaxErr (mm), or with
    ! \MaxUncert (mm) one whose k2 * sigma exceeds it on any axis.
    PROC scTcpApply(sctcpres Result, PERS tooldata Tool, PERS tooldata Backup, num MaxErr
        \num MaxUncert)
        VAR btnres answer;
        VAR pos delta;

        scTcpBookErrors;
        IF NOT MaxErr > 0 RAISE ERR_SC_BADARG;
        IF NOT Result.poses >= 3 RAISE ERR_SC_FEWPOSES;
        IF NOT Result.maxErr <= MaxErr RAISE ERR_SC_TCPRESID;
        IF Present(MaxUncert) CheckUncert Result, MaxUncert;
        delta := Result.tcp - Tool.tframe.trans;
        ! every line at most SC_TCP_UILINE characters for TCP and delta |x| < 10000 mm
        UIMsgBox \Header:="Apply the calibrated TCP? (mm)", "Old " + PosText(Tool.tframe.trans)
            \MsgLine2:="New " + PosText(Result.tcp) \MsgLine3:="Delta " + PosText(delta)
            \MsgLine4:="|Delta| " + NumToStr(VectMagn(delta), 3) + ", "
            + NumToStr(Result.poses, 0) + " poses"
            \MsgLine5:="Resid max " + NumToStr(Result.maxErr, 3) + " mean "
            + NumToStr(Result.meanErr, 3) \Buttons:=btnOKCancel \Icon:=iconInfo
            \Result:=answer;
        IF answer <> resOK RAISE ERR_SC_REJECTED;
        Backup := Tool;
        Tool.tframe.trans := Result.tcp;
    ENDPROC

    ! ERR_SC_TCPRESID unless k2 * sigma <= MaxUncert (mm) on every axis (and k2 known).
    LOCAL PROC CheckUncert(sctcpres Result, num MaxUncert)
        IF NOT MaxUncert > 0 RAISE ERR_SC_BADARG;
        IF NOT Result.k2 > 0 RAISE ERR_SC_TCPRESID;
        IF NOT Result.k2 * Result.sigma.x <= MaxUncert RAISE ERR_SC_TCPRESID;
        IF NOT Result.k2 * Result.sigma.y <= MaxUncert RAISE ERR_SC_TCPRESID;
        IF NOT Result.k2 * Result.sigma.z <= MaxUncert RAISE ERR_SC_TCPRESID;
    ENDPROC

    ! "[x, y, z]" with 3 decimals (at most 33 characters for |x| < 10000 mm).
    LOCAL FUNC string PosText(pos p)
        RETURN "[" + NumToStr(p.x, 3) + ", " + NumToStr(p.y, 3) + ", " + NumToStr(p.z, 3) + "]";
    ENDFUNC

    ! The cup method: seat the ball at Poses orientations of the pattern and solve. Start:
    ! the probe centre (Tool, wobj0) Height above the cup seat, tool z down the cup axis.
    ! Ends stiff at Start, ConfL \On.
    PROC scTcpCalibCup(PERS tooldata Tool, robtarget Start, num Poses, INOUT sctcpres Result
        \num Tilt \num Azimuths \num Spins \num Height \num Push \num Softness \num Settle
        \speeddata Travel \speeddata Approach \num SeatTol \num FreeTol \num Passes
        \num Relax)
        VAR sctcpargs arg;
        VAR pos axis;
        VAR pos seat;
        VAR pos tcpNow;
        VAR robtarget pHover;
        ! TRUE while soft servo may be on and the ball is not yet back at pHover
        VAR bool bSoft := FALSE;
        ! each pass's solution; Result gets the last one only after the return to Start
        VAR sctcpres resPass;

        scTcpBookErrors;
        ResolveArgs Poses, arg \Tilt?Tilt \Azimuths?Azimuths \Spins?Spins \Height?Height
            \Push?Push \Softness?Softness \Settle?Settle \Travel?Travel \Approach?Approach
            \SeatTol?SeatTol \FreeTol?FreeTol \Passes?Passes \Relax?Relax;
        SoftDeact;
        ! the pattern turns the wrist out of Start's quadrants: nearest configuration
        ! (docs/rapid-assumptions.md, z5); ConfL \On again on every exit path
        ConfL \Off;
        pHover := Start;
        axis := Rotate(Start.rot, [0, 0, 1]);
        seat := Start.trans + arg.height * axis;
        tcpNow := Tool.tframe.trans;
        FOR pass FROM 1 TO arg.passes DO
            CupPass Tool, Start, PassPoses(pass, Poses, arg), FullPass(pass, arg), arg, axis,
                seat, tcpNow, pHover, bSoft, resPass;
            tcpNow := resPass.tcp;
            seat := resPass.point;
        ENDFOR
        MoveL Start, arg.vTravel, fine, Tool \WObj:=wobj0;
        ConfL \On;
        Result := resPass;
    ERROR
        ! after a collision stop no motion is commanded: stiffen slowly and pass the error on
        IF ERRNO = ERR_COLL_STOP THEN
            scSoftStiffen;
            ConfL \On;
            RAISE;
        ENDIF
        ! soft servo may be on: back out to the hover pose, stiffen, pass the error on
        scSoftRetreat pHover, bSoft, arg.vTravel, arg.tolFree, Tool, wobj0;
        ConfL \On;
        RAISE;
    UNDO
        ! the ball may rest in the cup: stiffen slowly (docs/api.md, TcpCalib)
        scSoftStiffen;
        ConfL \On;
    ENDPROC

    ! Whether a pass runs the full pattern: every pass but the coarse first of several.
    LOCAL FUNC bool FullPass(num pass, sctcpargs arg)
        RETURN pass > 1 OR arg.passes = 1;
    ENDFUNC

    ! Poses of a pass: the coarse pass has Azimuths poses (at least 3), the others poses.
    LOCAL FUNC num PassPoses(num pass, num poses, sctcpargs arg)
        IF FullPass(pass, arg) RETURN poses;
        IF arg.azimuths < 3 RETURN 3;
        RETURN arg.azimuths;
    ENDFUNC

    ! One pass of n cup poses: each ball centre estimate (flange TCP tcpNow) Height above
    ! seat, turned to the pattern's orientation, seated, recorded; then solved into Result.
    LOCAL PROC CupPass(PERS tooldata Tool, robtarget Start, num n, bool full, sctcpargs arg,
        pos axis, pos seat, pos tcpNow, INOUT robtarget pHover, INOUT bool bSoft,
        INOUT sctcpres Result)
        VAR pose flange{SC_TCP_MAXPOSES};

        FOR i FROM 1 TO n DO
            TPWrite "TCP pose " + NumToStr(i, 0) + " of " + NumToStr(n, 0);
            pHover := HoverPose(i, n, full, arg, Tool, Start, axis, seat, tcpNow);
            MoveL pHover, arg.vTravel, fine, Tool \WObj:=wobj0;
            bSoft := TRUE;
            scSoftOn arg.softness;
            SeatBall pHover, axis, seat, tcpNow, arg, Tool, flange{i};
            scSoftBackOut pHover, bSoft, arg.vTravel, arg.tolFree, Tool, wobj0;
            SoftDeact;
        ENDFOR
        scTcpSolve flange, n, Result;
    ENDPROC

    ! The hover target of pose i of n: the ball centre estimate Height above seat, in the
    ! pattern's orientation.
    LOCAL FUNC robtarget HoverPose(num i, num n, bool full, sctcpargs arg, PERS tooldata Tool,
        robtarget Start, pos axis, pos seat, pos tcpNow)
        RETURN PlaceBall(Start, Tool.tframe, tcpNow, seat - arg.height * axis,
            Start.rot * PatternTurn(i, n, full, arg));
    ENDFUNC

    ! The end of the push from pHover: Height + Push down the cup axis.
    LOCAL FUNC robtarget PushEnd(robtarget pHover, pos axis, sctcpargs arg)
        VAR robtarget pEnd;

        pEnd := pHover;
        pEnd.trans := pHover.trans + (arg.height + arg.push) * axis;
        RETURN pEnd;
    ENDFUNC

    ! The rotation (tool frame of Start) of pose i of n: tilt towards the azimuth, then the
    ! spin about the tilted tool z. full FALSE: the coarse pass (COARSE tilt, at least 3
    ! azimuths, no spin).
    LOCAL FUNC orient PatternTurn(num i, num n, bool full, sctcpargs arg)
        VAR num nAzimuths;
        VAR num phi;
        VAR num psi := 0;
        VAR num spinIndex;
        VAR num theta;

        theta := arg.tilt;
        nAzimuths := arg.azimuths;
        IF NOT full THEN
            theta := COARSE * arg.tilt;
            IF nAzimuths < 3 nAzimuths := 3;
        ENDIF
        phi := 360 * ((i - 1) MOD nAzimuths) / nAzimuths;
        spinIndex := ((i - 1) DIV nAzimuths) MOD arg.spins;
        IF full AND arg.spins > 1 psi := SC_TCP_SPINSPAN * (spinIndex / (arg.spins - 1) - 0.5);
        RETURN OrientZYX(phi, theta, 0) * OrientZYX(psi - phi, 0, 0);
    ENDFUNC

    ! The Tool target (Start's configuration) whose probe centre, for the flange TCP tcp,
    ! lies at posBall with the tool orientation rot.
    LOCAL FUNC robtarget PlaceBall(robtarget Start, pose toolFrame, pos tcp, pos posBall,
        orient rot)
        VAR pose flange;
        VAR robtarget pTarget;

        flange.rot := rot * Conj(toolFrame.rot);
        flange.trans := posBall - Rotate(flange.rot, tcp);
        pTarget := Start;
        pTarget.trans := PoseVect(flange, toolFrame.trans);
        pTarget.rot := rot;
        RETURN pTarget;
    ENDFUNC

    ! Under soft servo: push the ball down the cup axis to Push below the seat, settle,
    ! check the contact (ERR_SC_NOCONTACT), relax (Relaxed), record the flange pose and check
    ! its place (ERR_SC_NOSEAT: the centre estimate more than SeatTol from the seat).
    LOCAL PROC SeatBall(robtarget pHover, pos axis, pos seat, pos tcpNow, sctcpargs arg,
        PERS tooldata Tool, INOUT pose Flange)
        VAR robtarget pEnd;
        VAR robtarget pNow;

        pEnd := PushEnd(pHover, axis, arg);
        MoveL pEnd, arg.vApproach, fine \Inpos:=scSoftStop(\Push), Tool \WObj:=wobj0;
        WaitTime arg.settle;
        pNow := CRobT(\Tool:=Tool \WObj:=wobj0);
        IF Distance(pNow.trans, pEnd.trans) < arg.tolFree RAISE ERR_SC_NOCONTACT;
        Relaxed arg, Tool;
        pNow := CRobT(\Tool:=tool0 \WObj:=wobj0);
        Flange := [pNow.trans, pNow.rot];
        IF Distance(PoseVect(Flange, tcpNow), seat) > arg.seatTol RAISE ERR_SC_NOSEAT;
    ENDPROC

    ! Relax times, still seated under soft servo: the reference to the reported position (a
    ! bounded stop point), settle. Each step shortens the overtravel, and with it the seat
    ! force and the drive trains' wind-up the reported pose includes.
    LOCAL PROC Relaxed(sctcpargs arg, PERS tooldata Tool)
        VAR robtarget pNow;
        VAR num k := 0;

        ! a WHILE loop: FOR k FROM 1 TO 0 would count down and run twice
        WHILE k < arg.relax DO
            pNow := CRobT(\Tool:=Tool \WObj:=wobj0);
            MoveL pNow, arg.vApproach, fine \Inpos:=scSoftStop(\Push), Tool \WObj:=wobj0;
            WaitTime arg.settle;
            k := k + 1;
        ENDWHILE
    ENDPROC

    ! scTcpCalibCup's arguments with their defaults, checked before any motion.
    LOCAL PROC ResolveArgs(num poses, INOUT sctcpargs arg \num Tilt \num Azimuths
        \num Spins \num Height \num Push \num Softness \num Settle \speeddata Travel
        \speeddata Approach \num SeatTol \num FreeTol \num Passes \num Relax)
        arg := [25, 4, 3, 20, 3, 100, 0.2, [50, 50, 200, 15], [10, 10, 200, 15], 3,
            SC_PRB_FREETOL, 2, DEFAULT_RELAX];
        IF Present(Tilt) arg.tilt := Tilt;
        IF Present(Azimuths) arg.azimuths := Azimuths;
        IF Present(Spins) arg.spins := Spins;
        IF Present(Height) arg.height := Height;
        IF Present(Push) arg.push := Push;
        IF Present(Softness) arg.softness := Softness;
        IF Present(Settle) arg.settle := Settle;
        IF Present(Travel) arg.vTravel := Travel;
        IF Present(Approach) arg.vApproach := Approach;
        IF Present(SeatTol) arg.seatTol := SeatTol;
        IF Present(FreeTol) arg.tolFree := FreeTol;
        IF Present(Passes) arg.passes := Passes;
        IF Present(Relax) arg.relax := Relax;
        CheckPoses poses;
        CheckPattern arg.tilt, arg.azimuths, arg.spins, arg.passes;
        IF (NOT arg.height > 0) OR (NOT arg.push > 0) OR arg.push > SC_PRB_MAXPUSH
            RAISE ERR_SC_BADARG;
        IF arg.settle < 0 OR arg.softness < 0 OR arg.softness > 100 RAISE ERR_SC_BADARG;
        IF (NOT arg.tolFree > 0) OR arg.tolFree >= arg.push OR arg.seatTol <= arg.tolFree
            RAISE ERR_SC_BADARG;
        IF arg.relax <> Trunc(arg.relax) OR arg.relax < 0 OR arg.relax > MAXRELAX
            RAISE ERR_SC_BADARG;
        IF arg.vTravel.v_tcp <= 0 OR arg.vTravel.v_ori <= 0 OR arg.vApproach.v_tcp <= 0
            OR arg.vApproach.v_ori <= 0 RAISE ERR_SC_BADARG;
    ENDPROC

    ! A number of poses or orientations: an integer 3..SC_TCP_MAXPOSES.
    LOCAL PROC CheckPoses(num poses)
        IF poses <> Trunc(poses) RAISE ERR_SC_BADARG;
        IF poses < 3 RAISE ERR_SC_FEWPOSES;
        IF poses > SC_TCP_MAXPOSES RAISE ERR_SC_BADARG;
    ENDPROC

    ! The pattern: 0 < tilt <= SC_TCP_MAXTILT, integer azimuths, spins >= 1, passes 1..3.
    LOCAL PROC CheckPattern(num tilt, num azimuths, num spins, num passes)
        IF (NOT tilt > 0) OR tilt > SC_TCP_MAXTILT RAISE ERR_SC_BADARG;
        IF azimuths <> Trunc(azimuths) OR azimuths < 1 RAISE ERR_SC_BADARG;
        IF spins <> Trunc(spins) OR spins < 1 RAISE ERR_SC_BADARG;
        IF passes <> Trunc(passes) OR passes < 1 OR passes > 3 RAISE ERR_SC_BADARG;
    ENDPROC

    ! The variant without a cup: ProbeSphere and scFitSphere at Orientations orientations of
    ! the pattern about the sphere centre (Reference as ProbeSphere's); the fitted centres
    ! become virtual flange poses o_k = c_k - R_k t_tool for scTcpSolve (Result.point is the
    ! sphere centre). Between orientations the probe turns in place at the top outer point
    ! (free air, SC_PRB_OUTERGAP above the contact sphere) and travels stiff along the great
    ! circle about the centre estimate (scPrbTravel: every chord keeps half the air gap).
    ! Ends stiff at Reference's top outer point, ConfL \On.
    PROC scTcpCalibSphere(PERS tooldata Tool, robtarget Reference, num Orientations,
        INOUT sctcpres Result \num Tilt \num Azimuths \num Spins \num ContactRadius
        \num Touches \num Cap \num Standoff \num Push \num Settle \num Softness
        \num Passes)
        VAR sctcpargs arg;
        VAR sctcpsph sph;
        VAR pos posCentre;
        VAR pos tcpNow;
        VAR robtarget pTop;
        ! each pass's solution; Result gets the last one only at the end
        VAR sctcpres resPass;

        scTcpBookErrors;
        ResolveArgs Orientations, arg \Tilt?Tilt \Azimuths?Azimuths \Spins?Spins
            \Push?Push \Settle?Settle \Softness?Softness \Passes?Passes;
        ResolveSphere arg, sph \ContactRadius?ContactRadius \Touches?Touches \Cap?Cap
            \Standoff?Standoff \Push?Push;
        SoftDeact;
        ConfL \Off;
        posCentre := Reference.trans + sph.radContact * Rotate(Reference.rot, [0, 0, 1]);
        tcpNow := Tool.tframe.trans;
        ! straight out along the approach axis: Reference lies at the contact surface
        pTop := RelTool(Reference, 0, 0, -SC_PRB_OUTERGAP);
        MoveL pTop, arg.vTravel, fine, Tool \WObj:=wobj0;
        FOR pass FROM 1 TO arg.passes DO
            SpherePass Tool, Reference, PassPoses(pass, Orientations, arg), FullPass(pass, arg),
                arg, sph, posCentre, tcpNow, pTop, resPass;
            tcpNow := resPass.tcp;
            posCentre := resPass.point;
        ENDFOR
        TopTravel pTop, Reference, sph.radContact, arg.vTravel, Tool;
        ConfL \On;
        Result := resPass;
    ERROR
        ! ProbeSphere has backed out and stiffened: switch the supervision back, pass it on
        ConfL \On;
        RAISE;
    UNDO
        ! ProbeSphere's UNDO stiffens; the supervision goes back on
        ConfL \On;
    ENDPROC

    ! The sphere variant's own arguments with their defaults (Push 4: the push to rc - Push),
    ! checked before any motion: what ProbeSphere would refuse, and Cap + Tilt within
    ! SC_PRB_MAXCAP (the tilt adds to the cap: beyond it the approach comes from below).
    LOCAL PROC ResolveSphere(INOUT sctcpargs arg, INOUT sctcpsph sph \num ContactRadius
        \num Touches \num Cap \num Standoff \num Push)
        sph := [15, 8, 90, 4];
        IF Present(ContactRadius) sph.radContact := ContactRadius;
        IF Present(Touches) sph.touches := Touches;
        IF Present(Cap) sph.cap := Cap;
        IF Present(Standoff) sph.standoff := Standoff;
        arg.push := 4;
        IF Present(Push) arg.push := Push;
        IF sph.touches <> Trunc(sph.touches) OR sph.touches < 4 OR sph.touches > SC_PRB_MAXPTS
            RAISE ERR_SC_BADARG;
        IF (NOT sph.cap > 0) OR sph.cap + arg.tilt > SC_PRB_MAXCAP RAISE ERR_SC_BADARG;
        IF (NOT arg.push > 0) OR arg.push > SC_PRB_MAXPUSH OR arg.push >= sph.radContact
            RAISE ERR_SC_BADARG;
        IF arg.tolFree >= arg.push OR arg.tolFree >= sph.standoff RAISE ERR_SC_BADARG;
        IF (NOT sph.standoff > 0) OR sph.standoff >= SC_PRB_OUTERGAP RAISE ERR_SC_BADARG;
    ENDPROC

    ! One pass of n orientations: per orientation the travel to its top outer point, the
    ! sphere probed and fitted, its centre made a virtual flange pose; then solved into Result.
    LOCAL PROC SpherePass(PERS tooldata Tool, robtarget Reference, num n, bool full,
        sctcpargs arg, sctcpsph sph, pos posCentre, pos tcpNow, INOUT robtarget pTop,
        INOUT sctcpres Result)
        VAR pose flange{SC_TCP_MAXPOSES};
        VAR pos posTouch{SC_PRB_MAXPTS};
        VAR robtarget pRef;
        VAR pos posFitted;
        VAR num radFitted;

        FOR i FROM 1 TO n DO
            pRef := SphereRef(i, n, full, arg, sph, Tool, Reference, posCentre, tcpNow);
            TopTravel pTop, pRef, sph.radContact, arg.vTravel, Tool;
            ProbeSphere Tool, wobj0, pRef, sph.touches, posTouch \ContactRadius:=sph.radContact
                \Cap:=sph.cap \Standoff:=sph.standoff \InnerRadius:=sph.radContact - arg.push
                \Settle:=arg.settle \Softness:=arg.softness;
            scFitSphere posTouch, posFitted, radFitted \Count:=sph.touches;
            flange{i}.rot := pRef.rot * Conj(Tool.tframe.rot);
            flange{i}.trans := posFitted - Rotate(flange{i}.rot, Tool.tframe.trans);
        ENDFOR
        scTcpSolve flange, n, Result;
    ENDPROC

    ! ProbeSphere's Reference for orientation i of n: the ball estimate ContactRadius from the
    ! centre estimate against the turned tool z.
    LOCAL FUNC robtarget SphereRef(num i, num n, bool full, sctcpargs arg, sctcpsph sph,
        PERS tooldata Tool, robtarget Reference, pos posCentre, pos tcpNow)
        VAR orient rot;

        rot := Reference.rot * PatternTurn(i, n, full, arg);
        RETURN PlaceBall(Reference, Tool.tframe, tcpNow,
            posCentre - sph.radContact * Rotate(rot, [0, 0, 1]), rot);
    ENDFUNC

    ! From the top outer point pTop (stiff, in free air) to pRef's: turn in place into pRef's
    ! orientation, then along the great circle about pRef's centre; pTop becomes the new one.
    LOCAL PROC TopTravel(INOUT robtarget pTop, robtarget pRef, num radContact,
        speeddata vTravel, PERS tooldata Tool)
        VAR robtarget pCentre;
        VAR robtarget pTurn;
        VAR pos posOff;
        VAR pos dirNow;

        pCentre := RelTool(pRef, 0, 0, radContact);
        pTurn := pTop;
        pTurn.rot := pRef.rot;
        MoveL pTurn, vTravel, fine, Tool \WObj:=wobj0;
        posOff := pTop.trans - pCentre.trans;
        dirNow := Rotate(Conj(pRef.rot), (1 / VectMagn(posOff)) * posOff);
        scPrbTravel pCentre, dirNow, [0, 0, -1], radContact, radContact + SC_PRB_OUTERGAP,
            vTravel, Tool, wobj0;
        pTop := RelTool(pRef, 0, 0, -SC_PRB_OUTERGAP);
    ENDPROC
ENDMODULE
