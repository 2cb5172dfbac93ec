MODULE scLocate(SYSMODULE, NOSTEPIN)
    ! Copyright (c) 2026 the SphereCal contributors; MIT licence (LICENSE in the repository).
    !
    ! SphereCal scLocate: find a sphere that stands up to Reach - 1 mm from its nominal place
    ! with a few coarse touches under soft servo, so that ProbeSphere can then be taught at
    ! the located centre. Needs scProbe (soft-servo helpers, scPrbTravel, its errors), SphereFit
    ! (scFitSphere) and LinAlgQR (ERR_SC_BADARG).
    !
    ! Public:
    !   scLocateSphere Tool, WObj, Reference, Centre [\ContactRadius] [\Reach] [\Softness]
    !       [\Search] [\Travel] [\Settle] [\FreeTol] [\Located] [\CycleTime]
    !   scLocBookErrors   books ERR_SC_LOCFIT and scProbe's errors (scProbeBookErrors)
    !   CONST SC_LOC_REACH, SC_LOC_STEP, SC_LOC_FITTOL
    !   Reference as ProbeSphere's: the probe centre ContactRadius above the nominal sphere
    !   centre, tool z pointing at the sphere. Centre gets the located sphere centre in WObj,
    !   \Located a copy of Reference moved by the same offset (ProbeSphere's Reference at the
    !   located sphere). Writes "Locating i of 5" on the pendant. No module data carries
    !   state between calls. RECORD sclocargs is internal (the resolved arguments).
    !
    ! Touches: one straight down the tool axis, four at 45 deg from it, 90 deg apart. Each:
    ! stiff travel at ro = rc + Reach + SC_PRB_OUTERGAP from the nominal centre; soft servo on;
    ! a soft search to rc + Reach in steps of at most SC_PRB_SEARCHSTEP (held:
    ! ERR_SC_EARLYCONTACT); the locating search to rc - Reach in steps of at most SC_LOC_STEP,
    ! each checked; the first held step is the contact and its reading the point (the push
    ! past the contact is at most one step + the undetected depth, < 2 * SC_LOC_STEP <=
    ! SC_PRB_MAXPUSH); the checked soft back-out to ro; soft servo off. Every stiff move keeps
    ! at least rc + SC_PRB_OUTERGAP / 2 from any sphere centre within Reach of nominal. The
    ! limit: every line meets a sphere whose centre lies within Reach (< ContactRadius) of
    ! nominal; less the depth a touch needs to be seen held, stated as Reach - 1 mm
    ! (docs/api.md, scLocateSphere, "The limit").
    ! Soft servo is off on every exit path (normal, ERROR, UNDO).
    !
    ! Errors RAISEd to the caller (see docs/api.md):
    !   ERR_SC_NOCONTACT     a locating search reached rc - Reach without contact: the sphere
    !                        is missing or beyond the limit (backed out, stiff)
    !   ERR_SC_EARLYCONTACT  held before rc + Reach (an obstacle, or the sphere further than
    !                        Reach towards the probe); or a back-out ended more than FreeTol
    !                        from its target (stiffened slowly where it stands). On touch 1's
    !                        first step in free air: lower Softness or check the load data
    !   ERR_SC_LOCFIT        the five points do not lie on one sphere of radius rc within
    !                        SC_LOC_FITTOL (a touch met something else, a wrong ContactRadius
    !                        or another sphere size); raised stiff at the top outer point
    !   ERR_SC_BADARG        ContactRadius <= 0, Reach < SC_LOC_STEP or >= ContactRadius,
    !                        FreeTol <= 0 or >= SC_LOC_STEP, Settle < 0, Softness outside
    !                        0..100, a speed <= 0 (before any motion)
    !   Errors of scFitSphere and of the motion instructions (ERR_COLL_STOP, ...) are passed
    !   on unchanged, with soft servo off.

    ! Default of \Reach, mm: the locating search covers rc - Reach .. rc + Reach on each line.
    CONST num SC_LOC_REACH := 10;
    ! Longest locating step, mm: bounds the push past the contact (one step + the undetected
    ! depth, about FreeTol < one step: within SC_PRB_MAXPUSH = 5 mm) and so the force.
    CONST num SC_LOC_STEP := 2;
    ! Largest residual of a touch from the fitted sphere of radius rc, mm: beyond it a touch
    ! met something else. The soft readings lag the contact by well under 1 mm (docs/api.md).
    CONST num SC_LOC_FITTOL := 1;
    VAR errnum ERR_SC_LOCFIT := -1;
    ! Number of touches and the angle of touches 2..5 from the tool axis, degrees.
    LOCAL CONST num TOUCHES := 5;
    LOCAL CONST num TILT := 45;

    ! The arguments of one scLocateSphere call after their defaults.
    RECORD sclocargs
        num rc;
        num reach;
        num ro;
        speeddata vSearch;
        speeddata vTravel;
        num settle;
        num softness;
        num tolFree;
    ENDRECORD

    PROC scLocateSphere(PERS tooldata Tool, PERS wobjdata WObj, robtarget Reference,
        INOUT pos Centre \num ContactRadius \num Reach \num Softness \speeddata Search
        \speeddata Travel \num Settle \num FreeTol \INOUT robtarget Located
        \INOUT num CycleTime)
        VAR sclocargs arg;
        VAR clock clkCycle;
        VAR robtarget pCentre;
        VAR robtarget pOuter;
        VAR pos dirNow := [0, 0, -1];
        VAR pos points{TOUCHES};
        VAR pos c;
        VAR num r;
        VAR scsphfit fit;
        ! TRUE while the probe is inside the outer point on a touch line (soft servo may be
        ! on): the error path then backs out to pOuter first
        VAR bool bInside := FALSE;

        scLocBookErrors;
        ResolveArgs arg \ContactRadius?ContactRadius \Reach?Reach \Softness?Softness
            \Search?Search \Travel?Travel \Settle?Settle \FreeTol?FreeTol;
        ClkReset clkCycle;
        ClkStart clkCycle;
        ! stiff from the start, whatever the caller left active
        SoftDeact;
        pCentre := RelTool(Reference, 0, 0, arg.rc);
        pOuter := OnLine(pCentre, arg.ro, dirNow);
        MoveL pOuter, arg.vTravel, fine, Tool \WObj:=WObj;
        FOR i FROM 1 TO TOUCHES DO
            LocateTouch i, pCentre, arg, dirNow, pOuter, bInside, Tool, WObj, points{i};
        ENDFOR
        scPrbTravel pCentre, dirNow, [0, 0, -1], arg.rc + arg.reach, arg.ro, arg.vTravel,
            Tool, WObj;
        c := pCentre.trans;
        scFitSphere points, c, r \FixedRadius:=arg.rc \Result:=fit;
        IF fit.maxErr > SC_LOC_FITTOL RAISE ERR_SC_LOCFIT;
        Centre := c;
        IF Present(Located) THEN
            Located := Reference;
            Located.trans := Reference.trans + c - pCentre.trans;
        ENDIF
        ClkStop clkCycle;
        IF Present(CycleTime) CycleTime := ClkRead(clkCycle);
    ERROR
        ! after a collision stop no motion is commanded: stiffen slowly and pass the error on
        IF ERRNO = ERR_COLL_STOP THEN
            scSoftStiffen;
            RAISE;
        ENDIF
        scSoftRetreat pOuter, bInside, arg.vTravel, arg.tolFree, Tool, WObj;
        RAISE;
    UNDO
        ! the probe may rest on the sphere: stiffen slowly (docs/api.md, scLocateSphere)
        scSoftStiffen;
    ENDPROC

    ! Book ERR_SC_LOCFIT and scProbe's errors when still -1 (docs/rapid-assumptions.md, u).
    PROC scLocBookErrors()
        IF ERR_SC_LOCFIT = -1 BookErrNo ERR_SC_LOCFIT;
        scProbeBookErrors;
    ENDPROC

    ! scLocateSphere's arguments with their defaults, checked (ERR_SC_BADARG) before any
    ! motion. ro follows rc and Reach, so it is set after them.
    LOCAL PROC ResolveArgs(INOUT sclocargs arg \num ContactRadius \num Reach \num Softness
        \speeddata Search \speeddata Travel \num Settle \num FreeTol)
        arg := [15, SC_LOC_REACH, 0, [20, 10, 200, 15], [100, 100, 200, 15], 0.2, 100,
            SC_PRB_FREETOL];
        IF Present(ContactRadius) arg.rc := ContactRadius;
        IF Present(Reach) arg.reach := Reach;
        IF Present(Softness) arg.softness := Softness;
        IF Present(Search) arg.vSearch := Search;
        IF Present(Travel) arg.vTravel := Travel;
        IF Present(Settle) arg.settle := Settle;
        IF Present(FreeTol) arg.tolFree := FreeTol;
        arg.ro := arg.rc + arg.reach + SC_PRB_OUTERGAP;
        IF arg.rc <= 0 OR arg.reach < SC_LOC_STEP OR arg.reach >= arg.rc RAISE ERR_SC_BADARG;
        IF arg.tolFree <= 0 OR arg.tolFree >= SC_LOC_STEP RAISE ERR_SC_BADARG;
        IF arg.settle < 0 OR arg.softness < 0 OR arg.softness > 100 RAISE ERR_SC_BADARG;
        IF arg.vSearch.v_tcp <= 0 OR arg.vSearch.v_ori <= 0 RAISE ERR_SC_BADARG;
        IF arg.vTravel.v_tcp <= 0 OR arg.vTravel.v_ori <= 0 RAISE ERR_SC_BADARG;
    ENDPROC

    ! Touch i: stiff travel to its outer point, soft servo on, the soft search to rc + Reach
    ! (held: ERR_SC_EARLYCONTACT), the locating search to rc - Reach (not held:
    ! ERR_SC_NOCONTACT), settle, the reading into Point, the checked back-out, stiff. dirNow,
    ! pOuter and bInside are scLocateSphere's: its handler backs out to pOuter while bInside.
    LOCAL PROC LocateTouch(num i, robtarget pCentre, sclocargs arg, INOUT pos dirNow,
        INOUT robtarget pOuter, INOUT bool bInside, PERS tooldata Tool, PERS wobjdata WObj,
        INOUT pos Point)
        VAR pos d;
        VAR bool held;

        TPWrite "Locating " + NumToStr(i, 0) + " of " + NumToStr(TOUCHES, 0);
        d := TouchLine(i);
        scPrbTravel pCentre, dirNow, d, arg.rc + arg.reach, arg.ro, arg.vTravel, Tool, WObj;
        pOuter := OnLine(pCentre, arg.ro, d);
        bInside := TRUE;
        scSoftOn arg.softness;
        SearchLine pCentre, d, arg.ro, arg.rc + arg.reach, SC_PRB_SEARCHSTEP, arg, Tool, WObj,
            held, Point;
        IF held RAISE ERR_SC_EARLYCONTACT;
        SearchLine pCentre, d, arg.rc + arg.reach, arg.rc - arg.reach, SC_LOC_STEP, arg, Tool,
            WObj, held, Point;
        IF NOT held RAISE ERR_SC_NOCONTACT;
        WaitTime arg.settle;
        Point := CPos(\Tool:=Tool \WObj:=WObj);
        scSoftBackOut pOuter, bInside, arg.vTravel, arg.tolFree, Tool, WObj;
        SoftDeact;
    ENDPROC

    ! Under soft servo, along the line d from radius rFrom to rTo (from the nominal centre) in
    ! equal steps of at most maxStep, each a bounded stop point checked to end within tolFree
    ! of its target; stops at the first step that ends further away (Held, Reading its
    ! reported position).
    LOCAL PROC SearchLine(robtarget pCentre, pos d, num rFrom, num rTo, num maxStep,
        sclocargs arg, PERS tooldata Tool, PERS wobjdata WObj, INOUT bool Held,
        INOUT pos Reading)
        VAR num steps;
        VAR num k := 1;
        VAR robtarget pStep;

        steps := Trunc((rFrom - rTo) / maxStep);
        IF steps * maxStep < rFrom - rTo steps := steps + 1;
        Held := FALSE;
        WHILE (NOT Held) AND k <= steps DO
            pStep := OnLine(pCentre, rFrom - (rFrom - rTo) * k / steps, d);
            MoveL pStep, arg.vSearch, fine \Inpos:=scSoftStop(), Tool \WObj:=WObj;
            Reading := CPos(\Tool:=Tool \WObj:=WObj);
            Held := Distance(Reading, pStep.trans) > arg.tolFree;
            k := k + 1;
        ENDWHILE
    ENDPROC

    ! Outward unit direction of touch i in the tool frame of Reference: 1 along the tool's -z
    ! axis (straight down onto the sphere), 2..5 TILT from it, 90 deg apart.
    LOCAL FUNC pos TouchLine(num i)
        VAR num phi;

        IF i = 1 RETURN [0, 0, -1];
        phi := 90 * (i - 2);
        RETURN [Sin(TILT) * Sin(phi), Sin(TILT) * Cos(phi), (-Cos(TILT))];
    ENDFUNC

    ! The target at distance r from the nominal centre pCentre along the unit direction d
    ! (tool frame of Reference), in Reference's orientation.
    LOCAL FUNC robtarget OnLine(robtarget pCentre, num r, pos d)
        RETURN RelTool(pCentre, r * d.x, r * d.y, r * d.z);
    ENDFUNC
ENDMODULE
