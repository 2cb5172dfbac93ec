MODULE WobjCalib(SYSMODULE, NOSTEPIN)
    ! Copyright (c) 2026 the SphereCal contributors; MIT licence (LICENSE in the repository).
    !
    ! SphereCal WobjCalib: correct a work object from the measured centres of reference spheres
    ! on the fixture, with DefAccFrame, checked whichever way round the controller's DefAccFrame
    ! turns out to be. The nominal centres (CAD) are in the work object's object frame, the
    ! measured ones (ProbeSphere + scFitSphere) in world. The default corrects the uframe (the
    ! field convention: uframe = fixture, oframe = part, and the spheres are the fixture's);
    ! \OFrame corrects the oframe. Writing the wobjdata is a separate, operator-confirmed step
    ! (scWobjApply). Needs LinAlgQR only (ERR_SC_BADARG, ERR_SC_REJECTED).
    !
    ! Public (docs/api.md, section WobjCalib):
    !   scWobjCheckNominal Nominal, Count [\MinSpread]      before any motion
    !   scWobjCorrect WObj, Nominal, Measured, Count, Result [\Sigma] [\CommonSigma] [\OFrame]
    !       [\MaxErr] [\MeanErr] [\MatchTol] [\MinSpread] [\Diagnosis]
    !       \Diagnosis: on ERR_SC_FRAMECHECK / ERR_SC_WOBJRESID the rejected frame and its
    !       residuals (maxErr, meanErr, maxIndex, oframe, inverted; count 0: no result)
    !   scWobjWorstPair Nominal, Measured, Count, First, Second, Diff
    !       the pair whose distance differs most between the sets (for ERR_SC_MISMATCH)
    !   scWobjApply Result, WObj, Backup                     pendant old/new/shift, OK -> write
    !   scWobjBookErrors   books the errors below (and LinAlgQR's)
    !   RECORD scwobjres   frame, old, shift, transMm, rotDeg, maxErr, meanErr, maxIndex,
    !                      u95Pos, u95Rot, count, oframe, inverted
    !   CONST SC_WOBJ_MAXPTS, SC_WOBJ_MINPTS, SC_WOBJ_MINSPREAD, SC_WOBJ_MATCHTOL, SC_WOBJ_MAXERR,
    !       SC_WOBJ_MEANERR, SC_WOBJ_UILINE
    !
    ! Errors RAISEd to the caller (booked on first use; Result is unchanged after any):
    !   ERR_SC_BADARG     (LinAlgQR) Count not an integer, above an array or above
    !                     SC_WOBJ_MAXPTS; a tolerance <= 0; WObj held by the robot or moved by
    !                     a unit (robhold, NOT ufprog, ufmec not ""); \CommonSigma without
    !                     \Sigma; scWobjApply: a Result made for another frame than WObj's
    !   ERR_SC_FEWSPHERES fewer than 3 spheres (Count; scWobjApply: Result.count)
    !   ERR_SC_COLLINEAR  every nominal centre within MinSpread of one line
    !   ERR_SC_MISMATCH   a pair's distance differs by more than MatchTol between the nominal
    !                     and the measured set (swapped, mis-numbered or foreign sphere)
    !   ERR_SC_FRAMECHECK neither reading of DefAccFrame's result maps the points within its
    !                     MaxErr (docs/rapid-assumptions.md, z11)
    !   ERR_SC_WOBJRESID  largest residual above MaxErr or mean residual above MeanErr
    !   ERR_SC_REJECTED   (LinAlgQR) scWobjApply: the operator answered Cancel
    !   ERR_FRAME of DefAccFrame and the pendant's errors are passed on unchanged.

    ! Most spheres: DefAccFrame takes 3 to 10 point pairs.
    CONST num SC_WOBJ_MAXPTS := 10;
    ! Fewest spheres: DefAccFrame's least number of point pairs.
    CONST num SC_WOBJ_MINPTS := 3;
    ! Collinear limit, mm: the rotation about a line through the centres is undetermined.
    CONST num SC_WOBJ_MINSPREAD := 10;
    ! Largest accepted difference of a pair distance, nominal vs measured, mm (docs/api.md).
    CONST num SC_WOBJ_MATCHTOL := 1;
    ! Default tolerances of the largest and the mean residual, mm: above the 99th percentile
    ! of sound runs in the thesis cell with its worn axis 5 (docs/api.md, make wobj-study).
    CONST num SC_WOBJ_MAXERR := 0.3;
    CONST num SC_WOBJ_MEANERR := 0.2;
    ! Longest line of the scWobjApply dialog (docs/rapid-assumptions.md, z7).
    CONST num SC_WOBJ_UILINE := 40;
    ! What float32 rounding may add to a residual at robot coordinates, mm.
    LOCAL CONST num ROUNDTOL := 0.005;
    ! One-sided standard normal quantile of 95 % (the rotation bound).
    LOCAL CONST num Z95 := 1.6449;
    ! Standard normal quantile of 1 - 0.05 / n for n = 1..10 points: the bound at each point
    ! that holds for all n at once with 95 % (Bonferroni; docs/api.md, Uncertainty).
    LOCAL CONST num ZPOINTS{10} := [1.6449, 1.96, 2.128, 2.2414, 2.3263, 2.394, 2.4501,
        2.4977, 2.5393, 2.5758];
    LOCAL CONST num DEGPERRAD := 57.29578;

    VAR errnum ERR_SC_FEWSPHERES := -1;
    VAR errnum ERR_SC_COLLINEAR := -1;
    VAR errnum ERR_SC_MISMATCH := -1;
    VAR errnum ERR_SC_FRAMECHECK := -1;
    VAR errnum ERR_SC_WOBJRESID := -1;

    RECORD scwobjres
        ! the corrected uframe (default) or oframe (\OFrame)
        pose frame;
        ! the frame it replaces
        pose old;
        ! frame * c - old * c at the centroid c of the nominal centres, mm (in world for a
        ! uframe, in the uframe for an oframe)
        pos shift;
        ! |shift|, mm
        num transMm;
        ! rotation angle of frame relative to old, deg
        num rotDeg;
        ! largest and mean distance of a measured centre from its mapped nominal, mm
        num maxErr;
        num meanErr;
        ! the sphere (1..count) with maxErr
        num maxIndex;
        ! 95 % bound of the position error over the spheres, mm, and of the rotation, deg,
        ! from \Sigma and the residuals; -1: unknown (a negative sigma)
        num u95Pos;
        num u95Rot;
        ! spheres used; 0: no result
        num count;
        ! TRUE: frame is an oframe
        bool oframe;
        ! TRUE: DefAccFrame's result had to be inverted (the other reading)
        bool inverted;
    ENDRECORD

    ! Book the errors of WobjCalib and LinAlgQR when still -1 (docs/rapid-assumptions.md, u).
    PROC scWobjBookErrors()
        IF ERR_SC_FEWSPHERES = -1 BookErrNo ERR_SC_FEWSPHERES;
        IF ERR_SC_COLLINEAR = -1 BookErrNo ERR_SC_COLLINEAR;
        IF ERR_SC_MISMATCH = -1 BookErrNo ERR_SC_MISMATCH;
        IF ERR_SC_FRAMECHECK = -1 BookErrNo ERR_SC_FRAMECHECK;
        IF ERR_SC_WOBJRESID = -1 BookErrNo ERR_SC_WOBJRESID;
        scLsqBookErrors;
    ENDPROC

    ! The checks of the nominal set alone, to run before any motion: Count an integer
    ! 3..SC_WOBJ_MAXPTS within Nominal, not all within MinSpread (default SC_WOBJ_MINSPREAD) mm
    ! of one line.
    PROC scWobjCheckNominal(pos Nominal{*}, num Count \num MinSpread)
        VAR num spread := SC_WOBJ_MINSPREAD;

        scWobjBookErrors;
        IF Present(MinSpread) spread := MinSpread;
        CheckCount Count, Dim(Nominal, 1);
        CheckSpread Nominal, Count, spread;
    ENDPROC

    ! The corrected frame of WObj (read only) from Nominal{1..Count} (object frame) and
    ! Measured{1..Count} (world), checked; Result is written only when every check passed.
    ! \Sigma: 1-sigma of each measured centre (scsphfit.sigma); \CommonSigma: 1-sigma (world
    ! axes) of an error common to all centres (the TCP's). Tolerances in mm. The u95 bounds use
    ! the larger of \Sigma's variance and the fit's residual one (also without \Sigma).
    ! \Diagnosis: on ERR_SC_FRAMECHECK or ERR_SC_WOBJRESID it gets the refused frame and
    ! residuals, count 0.
    PROC scWobjCorrect(wobjdata WObj, pos Nominal{*}, pos Measured{*}, num Count,
        INOUT scwobjres Result \pos Sigma{*} \pos CommonSigma \switch OFrame \num MaxErr
        \num MeanErr \num MatchTol \num MinSpread \INOUT scwobjres Diagnosis)
        VAR robtarget one{SC_WOBJ_MAXPTS};
        VAR robtarget two{SC_WOBJ_MAXPTS};
        VAR scwobjres res;
        VAR num tolMax := SC_WOBJ_MAXERR;
        VAR num tolMean := SC_WOBJ_MEANERR;
        VAR num tolMatch := SC_WOBJ_MATCHTOL;
        VAR num spread := SC_WOBJ_MINSPREAD;
        VAR num accMax;
        VAR num accMean;
        VAR pos common := [0, 0, 0];
        VAR num s2Fit := 0;

        scWobjBookErrors;
        IF Present(MaxErr) tolMax := MaxErr;
        IF Present(MeanErr) tolMean := MeanErr;
        IF Present(MatchTol) tolMatch := MatchTol;
        IF Present(MinSpread) spread := MinSpread;
        IF Present(CommonSigma) common := CommonSigma;
        IF (NOT tolMax > 0) OR (NOT tolMean > 0) OR (NOT tolMatch > 0) RAISE ERR_SC_BADARG;
        IF WObj.robhold OR (NOT WObj.ufprog) OR WObj.ufmec <> "" RAISE ERR_SC_BADARG;
        IF Present(CommonSigma) AND (NOT Present(Sigma)) RAISE ERR_SC_BADARG;
        CheckCount Count, Dim(Nominal, 1);
        IF Count > Dim(Measured, 1) RAISE ERR_SC_BADARG;
        IF Present(Sigma) THEN
            IF Count > Dim(Sigma, 1) RAISE ERR_SC_BADARG;
        ENDIF
        CheckSpread Nominal, Count, spread;
        CheckMatch Nominal, Measured, Count, tolMatch;
        res.oframe := Present(OFrame);
        PointLists WObj, Nominal, Measured, Count, res.oframe, one, two;
        res.frame := DefAccFrame(one, two, Count, accMax, accMean);
        ChooseReading one, two, Count, res;
        Residuals one, two, Count, res;
        IF Present(Diagnosis) THEN
            Diagnosis := res;
            Diagnosis.count := 0;
        ENDIF
        IF res.meanErr > accMax + ROUNDTOL RAISE ERR_SC_FRAMECHECK;
        IF res.maxErr > tolMax OR res.meanErr > tolMean RAISE ERR_SC_WOBJRESID;
        res.old := WObj.uframe;
        IF res.oframe res.old := WObj.oframe;
        Change one, Count, res;
        res.u95Pos := -1;
        res.u95Rot := -1;
        IF Present(Sigma) s2Fit := FitVariance(Sigma, common, Count);
        IF s2Fit >= 0 Uncertainty Measured, s2Fit, SumSquares(res.frame, one, two, Count),
            common, Count, res;
        res.count := Count;
        Result := res;
    ENDPROC

    ! A sphere count: an integer, at most the array, 3..SC_WOBJ_MAXPTS.
    LOCAL PROC CheckCount(num count, num capacity)
        IF count <> Trunc(count) OR count > capacity RAISE ERR_SC_BADARG;
        IF count < SC_WOBJ_MINPTS RAISE ERR_SC_FEWSPHERES;
        IF count > SC_WOBJ_MAXPTS RAISE ERR_SC_BADARG;
    ENDPROC

    ! ERR_SC_COLLINEAR when every point lies within spread (> 0) of the line through the two
    ! points farthest apart (all points within spread of each other included).
    LOCAL PROC CheckSpread(pos p{*}, num n, num spread)
        VAR num far := -1;
        VAR num ia := 1;
        VAR num ib := 1;
        VAR pos dirLine;
        VAR num off := 0;
        VAR num d;

        IF NOT spread > 0 RAISE ERR_SC_BADARG;
        ! i up to n - 1 only: FOR j FROM n + 1 TO n would count down (rapid-assumptions e2)
        FOR i FROM 1 TO n - 1 DO
            FOR j FROM i + 1 TO n DO
                IF Distance(p{i}, p{j}) > far THEN
                    far := Distance(p{i}, p{j});
                    ia := i;
                    ib := j;
                ENDIF
            ENDFOR
        ENDFOR
        IF far < spread RAISE ERR_SC_COLLINEAR;
        dirLine := (1 / far) * (p{ib} - p{ia});
        FOR i FROM 1 TO n DO
            d := VectMagn(CrossProd(p{i} - p{ia}, dirLine));
            IF d > off off := d;
        ENDFOR
        IF off < spread RAISE ERR_SC_COLLINEAR;
    ENDPROC

    ! ERR_SC_MISMATCH when some pair's distance differs by more than tol between the sets.
    LOCAL PROC CheckMatch(pos Nominal{*}, pos Measured{*}, num n, num tol)
        VAR num first;
        VAR num second;
        VAR num diff;

        scWobjWorstPair Nominal, Measured, n, first, second, diff;
        IF diff > tol RAISE ERR_SC_MISMATCH;
    ENDPROC

    ! The pair First < Second of 1..Count whose distance differs most between the nominal and
    ! the measured set, and Diff = | |n_F - n_S| - |m_F - m_S| | (mm). A sphere swapped or
    ! mis-numbered is in the worst pair; ERR_SC_BADARG for a Count outside 2..the arrays.
    PROC scWobjWorstPair(pos Nominal{*}, pos Measured{*}, num Count, INOUT num First,
        INOUT num Second, INOUT num Diff)
        VAR num d;

        scWobjBookErrors;
        IF Count <> Trunc(Count) OR Count < 2 OR Count > Dim(Nominal, 1)
            OR Count > Dim(Measured, 1) RAISE ERR_SC_BADARG;
        Diff := -1;
        FOR i FROM 1 TO Count - 1 DO
            FOR j FROM i + 1 TO Count DO
                d := Abs(Distance(Nominal{i}, Nominal{j}) - Distance(Measured{i}, Measured{j}));
                IF d > Diff THEN
                    Diff := d;
                    First := i;
                    Second := j;
                ENDIF
            ENDFOR
        ENDFOR
    ENDPROC

    ! DefAccFrame's lists: uframe (default) one = oframe * nominal, two = measured (world);
    ! oframe: one = nominal, two = uframe^-1 * measured (each a target with a unit rotation).
    LOCAL PROC PointLists(wobjdata WObj, pos Nominal{*}, pos Measured{*}, num n, bool oframe,
        INOUT robtarget one{*}, INOUT robtarget two{*})
        VAR pose back;

        back := PoseInv(WObj.uframe);
        FOR i FROM 1 TO n DO
            ! only trans is read; a unit rotation keeps the targets valid (assumptions z11)
            one{i} := [[0, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]];
            two{i} := one{i};
            IF oframe THEN
                one{i}.trans := Nominal{i};
                two{i}.trans := PoseVect(back, Measured{i});
            ELSE
                one{i}.trans := PoseVect(WObj.oframe, Nominal{i});
                two{i}.trans := Measured{i};
            ENDIF
        ENDFOR
    ENDPROC

    ! res.frame holds DefAccFrame's result: keep the manual's reading (two ~ frame * one)
    ! unless the inverse leaves a smaller sum of squared residuals (inverted := TRUE).
    LOCAL PROC ChooseReading(robtarget one{*}, robtarget two{*}, num n, INOUT scwobjres res)
        res.inverted := SumSquares(PoseInv(res.frame), one, two, n)
            < SumSquares(res.frame, one, two, n);
        IF res.inverted res.frame := PoseInv(res.frame);
    ENDPROC

    ! Sum over 1..n of |frame * one_i - two_i|^2.
    LOCAL FUNC num SumSquares(pose frame, robtarget one{*}, robtarget two{*}, num n)
        VAR num sum := 0;
        VAR pos d;

        FOR i FROM 1 TO n DO
            d := PoseVect(frame, one{i}.trans) - two{i}.trans;
            sum := sum + DotProd(d, d);
        ENDFOR
        RETURN sum;
    ENDFUNC

    ! Distances |res.frame * one_i - two_i|: largest (and its index) and mean.
    LOCAL PROC Residuals(robtarget one{*}, robtarget two{*}, num n, INOUT scwobjres res)
        VAR num d;
        VAR num sum := 0;

        res.maxErr := -1;
        FOR i FROM 1 TO n DO
            d := Distance(PoseVect(res.frame, one{i}.trans), two{i}.trans);
            sum := sum + d;
            IF d > res.maxErr THEN
                res.maxErr := d;
                res.maxIndex := i;
            ENDIF
        ENDFOR
        res.meanErr := sum / n;
    ENDPROC

    ! The size of the correction: shift at the centroid c of the list one points, |shift|,
    ! and the angle of frame * old^-1 (from its vector part: exact for small angles in num).
    LOCAL PROC Change(robtarget one{*}, num n, INOUT scwobjres res)
        VAR pos c := [0, 0, 0];
        VAR pose rel;

        FOR i FROM 1 TO n DO
            c := c + one{i}.trans;
        ENDFOR
        c := (1 / n) * c;
        res.shift := PoseVect(res.frame, c) - PoseVect(res.old, c);
        res.transMm := VectMagn(res.shift);
        rel := PoseMult(res.frame, PoseInv(res.old));
        ! ATan2 returns degrees
        res.rotDeg := 2 * ATan2(VectMagn([rel.rot.q2, rel.rot.q3, rel.rot.q4]), Abs(rel.rot.q1));
    ENDPROC

    ! Pooled isotropic variance mean((sx^2 + sy^2 + sz^2) / 3) of Sigma{1..n}, mm^2; -1
    ! (unknown) when a sigma or common is negative (scsphfit.sigma -1: no redundancy).
    LOCAL FUNC num FitVariance(pos Sigma{*}, pos common, num n)
        VAR num s2 := 0;

        IF common.x < 0 OR common.y < 0 OR common.z < 0 RETURN -1;
        FOR i FROM 1 TO n DO
            IF Sigma{i}.x < 0 OR Sigma{i}.y < 0 OR Sigma{i}.z < 0 RETURN -1;
            s2 := s2 + DotProd(Sigma{i}, Sigma{i}) / 3;
        ENDFOR
        RETURN s2 / n;
    ENDFUNC

    ! u95Pos, u95Rot of the linearised rigid fit (docs/api.md, WobjCalib, Uncertainty): s2 the
    ! larger of s2Fit (known) and the residual variance sumSq / (3n - 6) (estimated, with
    ! 3n - 6 degrees of freedom), Cov(w) = s2 M^-1, Cov_i = (s2/n) I + diag(common^2)
    ! + [p_i]x Cov(w) [p_i]x^T about the centroid.
    LOCAL PROC Uncertainty(pos Measured{*}, num s2Fit, num sumSq, pos common, num n,
        INOUT scwobjres res)
        VAR num dof;
        VAR num s2;
        VAR pos c := [0, 0, 0];
        VAR num covW{3, 3};
        VAR num cov{3, 3};
        VAR num bound;

        dof := 3 * n - 6;
        s2 := sumSq / dof;
        IF s2Fit >= s2 THEN
            ! the fits' variance is known: no widening
            s2 := s2Fit;
            dof := 0;
        ENDIF
        FOR i FROM 1 TO n DO
            c := c + Measured{i};
        ENDFOR
        c := (1 / n) * c;
        RotationCov Measured, c, n, s2, covW;
        res.u95Rot := DEGPERRAD * Bound95(covW, Z95, dof, 0);
        res.u95Pos := 0;
        FOR i FROM 1 TO n DO
            PointCov Measured{i} - c, covW, s2 / n, common, cov;
            bound := Bound95(cov, ZPOINTS{n}, dof, DotProd(common, common));
            IF bound > res.u95Pos res.u95Pos := bound;
        ENDFOR
    ENDPROC

    ! Cov(w) = s2 * M^-1, M = sum (|p|^2 I - p p^T) over p = Measured{i} - c, inverted by
    ! cofactors (M is positive definite: CheckSpread refused collinear sets).
    LOCAL PROC RotationCov(pos Measured{*}, pos c, num n, num s2, INOUT num covW{*,*})
        VAR num m{3, 3};
        VAR num det;
        VAR pos p;

        FOR i FROM 1 TO n DO
            p := Measured{i} - c;
            m{1, 1} := m{1, 1} + p.y * p.y + p.z * p.z;
            m{2, 2} := m{2, 2} + p.x * p.x + p.z * p.z;
            m{3, 3} := m{3, 3} + p.x * p.x + p.y * p.y;
            m{1, 2} := m{1, 2} - p.x * p.y;
            m{1, 3} := m{1, 3} - p.x * p.z;
            m{2, 3} := m{2, 3} - p.y * p.z;
        ENDFOR
        covW{1, 1} := m{2, 2} * m{3, 3} - m{2, 3} * m{2, 3};
        covW{1, 2} := m{1, 3} * m{2, 3} - m{1, 2} * m{3, 3};
        covW{1, 3} := m{1, 2} * m{2, 3} - m{1, 3} * m{2, 2};
        covW{2, 2} := m{1, 1} * m{3, 3} - m{1, 3} * m{1, 3};
        covW{2, 3} := m{1, 2} * m{1, 3} - m{1, 1} * m{2, 3};
        covW{3, 3} := m{1, 1} * m{2, 2} - m{1, 2} * m{1, 2};
        covW{2, 1} := covW{1, 2};
        covW{3, 1} := covW{1, 3};
        covW{3, 2} := covW{2, 3};
        det := m{1, 1} * covW{1, 1} + m{1, 2} * covW{1, 2} + m{1, 3} * covW{1, 3};
        FOR i FROM 1 TO 3 DO
            FOR j FROM 1 TO 3 DO
                covW{i, j} := s2 * covW{i, j} / det;
            ENDFOR
        ENDFOR
    ENDPROC

    ! cov := varEach I + diag(common^2) + K covW K^T with K = [p]x (the error at p: t + w x p).
    LOCAL PROC PointCov(pos p, num covW{*,*}, num varEach, pos common, INOUT num cov{*,*})
        VAR num k{3, 3};

        k{1, 2} := -p.z;
        k{1, 3} := p.y;
        k{2, 1} := p.z;
        k{2, 3} := -p.x;
        k{3, 1} := -p.y;
        k{3, 2} := p.x;
        FOR a FROM 1 TO 3 DO
            FOR b FROM 1 TO 3 DO
                cov{a, b} := 0;
                FOR i FROM 1 TO 3 DO
                    FOR j FROM 1 TO 3 DO
                        cov{a, b} := cov{a, b} + k{a, i} * covW{i, j} * k{b, j};
                    ENDFOR
                ENDFOR
            ENDFOR
        ENDFOR
        cov{1, 1} := cov{1, 1} + varEach + common.x * common.x;
        cov{2, 2} := cov{2, 2} + varEach + common.y * common.y;
        cov{3, 3} := cov{3, 3} + varEach + common.z * common.z;
    ENDPROC

    ! Bound b with P(|e| <= b) ~ the normal quantile z's probability for e ~ N(0, S): |e|^2
    ! moment-matched to g chi2(h), h = tr(S)^2 / tr(S^2). dof > 0: S less a part of trace
    ! known is an estimated variance with dof degrees of freedom, |e|^2 / tr(S) ~ F(h, dof')
    ! with Satterthwaite's dof' = dof (tr / (tr - known))^2, quantile by Paulson's cube-root
    ! approximation; dof = 0: S known, its limit (Wilson-Hilferty). Positive denominator for
    ! dof' >= 3 and z <= 2.6 (ZPOINTS).
    LOCAL FUNC num Bound95(num s{*,*}, num z, num dof, num known)
        VAR num tr := 0;
        VAR num tr2 := 0;
        VAR num a;
        VAR num b := 0;
        VAR num x;

        FOR i FROM 1 TO 3 DO
            tr := tr + s{i, i};
            FOR j FROM 1 TO 3 DO
                tr2 := tr2 + s{i, j} * s{i, j};
            ENDFOR
        ENDFOR
        IF NOT tr > 0 RETURN 0;
        a := 2 * tr2 / (9 * tr * tr);
        IF dof > 0 b := 2 / (9 * dof) * ((tr - known) / tr) * ((tr - known) / tr);
        x := (1 - a) * (1 - b) + z * Sqrt(a * (1 - b) * (1 - b) + b * (1 - a) * (1 - a)
            - z * z * a * b);
        x := x / ((1 - b) * (1 - b) - z * z * b);
        RETURN Sqrt(tr * x * x * x);
    ENDFUNC

    ! Write Result.frame into WObj's uframe (or oframe) after the operator accepted it on the
    ! pendant; Backup gets the old WObj first. Refused before anything is shown: a Result of
    ! fewer than 3 spheres, or one made for another frame than WObj's present one.
    PROC scWobjApply(scwobjres Result, PERS wobjdata WObj, PERS wobjdata Backup)
        VAR btnres answer;
        VAR pose now;
        VAR string name := "uframe";

        scWobjBookErrors;
        IF NOT Result.count >= SC_WOBJ_MINPTS RAISE ERR_SC_FEWSPHERES;
        now := WObj.uframe;
        IF Result.oframe THEN
            now := WObj.oframe;
            name := "oframe";
        ENDIF
        IF NOT SameFrame(now, Result.old) RAISE ERR_SC_BADARG;
        ! every line at most SC_WOBJ_UILINE characters (docs/api.md, scWobjApply)
        UIMsgBox \Header:="Apply the corrected " + name + "? (mm, deg)",
            "Old " + PosText(Result.old.trans) \MsgLine2:="New " + PosText(Result.frame.trans)
            \MsgLine3:="Shift " + PosText(Result.shift) \MsgLine4:="|Shift| "
            + NumToStr(Result.transMm, 3) + " rot " + NumToStr(Result.rotDeg, 3) + ", "
            + NumToStr(Result.count, 0) + " spheres" \MsgLine5:=ErrText(Result)
            \Buttons:=btnOKCancel \Icon:=iconInfo \Result:=answer;
        IF answer <> resOK RAISE ERR_SC_REJECTED;
        Backup := WObj;
        IF Result.oframe THEN
            WObj.oframe := Result.frame;
        ELSE
            WObj.uframe := Result.frame;
        ENDIF
    ENDPROC

    ! Whether two frames are the same to 0.001 mm and 1E-6 per quaternion component.
    LOCAL FUNC bool SameFrame(pose a, pose b)
        RETURN Distance(a.trans, b.trans) <= 0.001 AND Abs(a.rot.q1 - b.rot.q1)
            + Abs(a.rot.q2 - b.rot.q2) + Abs(a.rot.q3 - b.rot.q3) + Abs(a.rot.q4 - b.rot.q4)
            <= 1E-6;
    ENDFUNC

    ! "Resid max/mean, u95 pos/rot" (at most 38 characters for values below 100).
    LOCAL FUNC string ErrText(scwobjres Result)
        VAR string text;

        text := "Resid " + NumToStr(Result.maxErr, 3) + "/" + NumToStr(Result.meanErr, 3);
        IF Result.u95Pos < 0 RETURN text + ", u95 unknown";
        RETURN text + ", u95 " + NumToStr(Result.u95Pos, 3) + "/" + NumToStr(Result.u95Rot, 3);
    ENDFUNC

    ! "[x, y, z]" with 3 decimals (at most 33 characters for |x| < 10000 mm). TcpCalib has the
    ! same LOCAL function: kept twice so that WobjCalib needs LinAlgQR only.
    LOCAL FUNC string PosText(pos p)
        RETURN "[" + NumToStr(p.x, 3) + ", " + NumToStr(p.y, 3) + ", " + NumToStr(p.z, 3) + "]";
    ENDFUNC
ENDMODULE
